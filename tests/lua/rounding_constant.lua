-- rounding_constant.lua - an output constant but for rounding (a cap every
-- run reaches, give or take a few units in the last place) is that
-- constant for every method: its reported error is 0, not a ratio of
-- rounding noise to rounding noise, its Sobol indices are 0, and its fit
-- check stays quiet. An output that varies by 1e-9 of its size still
-- varies.
local inputs = { uq.uniform(-1, 1, "a"), uq.normal(0, 1, "b") }
local c = 5.5842737268826
local function capped(a, b) return c + 4e-15 * a - 2e-15 * math.abs(b) end
local function small(a, b) return c + 1e-9 * (a + 0.5 * b) end

for _, method in ipairs { "auto", "lars", "omp", "ols", "pce_regression" } do
  local opts = { method = method, samples = 60, design = "lhs", seed = 3 }
  if method == "pce_regression" then opts.order = 2 end
  local p = uq.pce(capped, inputs, opts)
  assert(p:loo("y") == 0, string.format("%s: error %g of a constant", method, p:loo("y")))
  assert(math.abs(p:mean("y") - c) <= 1e-13 * c, string.format("%s: mean %.17g", method,
                                                                p:mean("y")))
  assert(p:std("y") <= 1e-13 * c, string.format("%s: std %g", method, p:std("y")))
  assert(p.warning == nil, string.format("%s: warns %s", method, tostring(p.warning)))
  local s = p:sobol("y")
  for _, name in ipairs { "a", "b" } do
    assert(not (s.total[name] > 0), string.format("%s: total index of %s %g", method, name,
                                                  s.total[name]))
  end
  local v = uq.pce(small, inputs, opts)
  assert(v:loo("y") < 1e-6 and v:std("y") > 0, string.format("%s: 1e-9 variation: error %g, "
    .. "std %g", method, v:loo("y"), v:std("y")))
end

local pf = uq.sobol(capped, inputs, { samples = 200, seed = 1 }).y
for _, name in ipairs { "a", "b" } do
  assert(pf.total[name] == 0 and pf.first[name] == 0,
         string.format("pick-freeze: %s first %g total %g", name, pf.first[name], pf.total[name]))
end
print("rounding: a constant but for rounding is that constant for 5 methods and pick-freeze")
