-- distributions.lua - each distribution against its closed forms: the mean
-- and variance of 10^6 draws within 5 standard errors of them, quantiles
-- within their order-statistic intervals at 99.9% (closed-form quantiles:
-- gamma(1, theta) is exponential, beta(2, 1) has CDF x^2), the germ value
-- of a physical value back to it, and a PCE of y = x that gives the mean
-- and variance to 1e-10 (each germ has its own polynomials, so y = x is of
-- degree 1 in it: by projection on the 2-point Gauss rule of the germ, and
-- by regression). Empirical distributions (from an array and from a CSV
-- column) have the data's moments, a tabulated one those of its
-- piecewise-linear quantile function, summed here from the table.
local check = require "check"
local refused = check.refused
local N = 1000000
local ln = math.log
local cases = {
  { uq.beta(2, 3, 1, 3, "x"), 1 + 2 * 2 / 5, 4 * 6 / (25 * 6) },
  { uq.beta(2, 1, 0, 1, "x"), 2 / 3, 1 / 18, function(q) return math.sqrt(q) end },
  { uq.gamma(3, 0.5, "x"), 1.5, 0.75 },
  { uq.gamma(1, 2, "x"), 2, 4, function(q) return -2 * ln(1 - q) end },
  { uq.triangular(0, 1, 3, "x"), 4 / 3, (0 + 1 + 9 - 0 - 0 - 3) / 18,
    function(q) return q < 1 / 3 and math.sqrt(3 * q) or 3 - math.sqrt((1 - q) * 6) end },
  { uq.truncnormal(0, 1, -1, 1, "x"), 0, 1 - 2 * math.exp(-0.5) / math.sqrt(2 * math.pi) /
    0.6826894921370859, function(q) return q == 0.5 and 0 or nil end },
  { uq.weibull(1.5, 2, "x"), 2 * 0.9027452929509336, 4 * (1.1906393487589990 - 0.9027452929509336 ^ 2),
    function(q) return 2 * (-ln(1 - q)) ^ (1 / 1.5) end },
  { uq.loguniform(1, 10, "x"), 9 / ln(10), (100 - 1) / (2 * ln(10)) - (9 / ln(10)) ^ 2,
    function(q) return 10 ^ q end },
}
-- an empirical distribution: the moments of its data (each of mass 1/n)
local data, sum = {}, 0
for i = 1, 400 do data[i] = 3 + math.sin(i) * (1 + (i % 7) / 7); sum = sum + data[i] end
local dmean, dvar = sum / #data, 0
for _, v in ipairs(data) do dvar = dvar + (v - dmean) ^ 2 / #data end
local csv = os.tmpname()
local f = assert(io.open(csv, "w"))
f:write("i,speed\n")
for i, v in ipairs(data) do f:write(string.format("%d,%.17g\n", i, v)) end
f:close()
cases[#cases + 1] = { uq.empirical(data, "x"), dmean, dvar }
cases[#cases + 1] = { uq.empirical({ file = csv, column = "speed" }, "x"), dmean, dvar }
os.remove(csv)
-- a tabulated exponential: atoms of 1/(2m) at the ends, uniform pieces of 1/m
local m, q = 300, {}
for i = 1, m do q[i] = -ln(1 - (i - 0.5) / m) end
local t1 = (q[1] + q[m]) / (2 * m)
local t2 = (q[1] ^ 2 + q[m] ^ 2) / (2 * m)
for i = 1, m - 1 do
  t1 = t1 + (q[i] + q[i + 1]) / (2 * m)
  t2 = t2 + (q[i] ^ 2 + q[i] * q[i + 1] + q[i + 1] ^ 2) / (3 * m)
end
cases[#cases + 1] = { uq.distribution { quantile = function(u) return -ln(1 - u) end,
                                        points = m, name = "x" }, t1, t2 - t1 ^ 2 }
for _, c in ipairs(cases) do
  local x, mean, var, quantile = c[1], c[2], c[3], c[4]
  local what = tostring(x)
  check.near(x.mean, mean, 1e-12 * math.max(1, math.abs(mean)), what .. ": mean in closed form")
  check.near(x.var, var, 1e-12 * math.max(1, var), what .. ": variance in closed form")
  local r = uq.montecarlo(function(v) return v end, { x }, { samples = N, seed = 7 })
  local m, se = r:mean("y")
  local v, sev = r:var("y")
  check.near(m, mean, 5 * se, what .. ": the draws' mean")
  check.near(v, var, 5 * sev, what .. ": the draws' variance")
  for _, q in ipairs { 0.1, 0.5, 0.9 } do
    local want = quantile and quantile(q)
    if want then
      local got, lo, hi = r:quantile("y", q, { ci = 0.999 })
      assert(lo <= want and want <= hi, string.format("%s: q %g: [%g, %g] misses %g", what, q,
                                                      lo, hi, want))
    end
  end
  -- a physical value to its germ and back: the draws' values at their germs
  local p = uq.pce(function(v) return v end, { x }, { order = 12, design = "tensor", level = 30 })
  local germs, values = r:points(), r:sample("y")
  for i = 1, 5 do
    check.near(p:eval({ x = values[i] }).y, p:eval(germs[i]).y,
               1e-9 * (1 + math.abs(values[i])), what .. ": the germ of a value")
  end
  local exact = { p,
    uq.pce(function(v) return v end, { x }, { order = 1, design = "tensor", level = 2 }),
    uq.pce(function(v) return v end, { x }, { order = 3, samples = 40 }) }
  for i, e in ipairs(exact) do
    check.near(e:mean("y"), mean, 1e-10 * (1 + math.abs(mean)), what .. ": a PCE's mean " .. i)
    check.near(e:var("y"), var, 1e-10 * var, what .. ": a PCE's variance " .. i)
  end
end
-- refusals, naming the parameter and the value
refused({ "uq.beta", "alpha", "got 0" }, uq.beta, 0, 1)
refused({ "uq.beta", "b", "> a = 2", "got 1" }, uq.beta, 1, 1, 2, 1)
refused({ "uq.gamma", "theta", "got -1" }, uq.gamma, 1, -1)
refused({ "uq.triangular", "c", "[0, 3]", "got 5" }, uq.triangular, 0, 5, 3)
refused({ "uq.truncnormal", "hi", "> lo = 1", "got 0" }, uq.truncnormal, 0, 1, 1, 0)
refused({ "uq.weibull", "k", "got nan" }, uq.weibull, 0 / 0, 1)
refused({ "uq.loguniform", "a", "got 0" }, uq.loguniform, 0, 1)
refused({ "uq.triangular", "b", "got no value" }, uq.triangular, 0, 1)
refused({ "eval", "x.x", "expected a value in [1, 3], got 5" }, function()
  return uq.pce(function(v) return v end, { uq.beta(2, 2, 1, 3, "x") }, { order = 2 }):eval { x = 5 }
end)
refused({ "uq.empirical", "values[2]", "expected a number, got string" }, uq.empirical,
        { 1, "a" })
refused({ "uq.empirical", "at least two distinct values" }, uq.empirical, { 2, 2 })
local small = os.tmpname()
f = assert(io.open(small, "w"))
f:write("a\n1\n2\n")
f:close()
refused({ "uq.empirical", "column", "got 'nope'" }, uq.empirical, { file = small, column = "nope" })
os.remove(small)
refused({ "uq.distribution", "quantile(0.25)", "boom" }, uq.distribution,
        { quantile = function(u) if u > 0.2 then error("boom") end return u end, points = 2 })
refused({ "uq.distribution", "quantiles[2]", "does not decrease" }, uq.distribution,
        { quantile = function(u) return -u end })
refused({ "uq.distribution", "points", "got 1" }, uq.distribution,
        { quantile = function(u) return u end, points = 1 })
refused({ "uq.distribution", "quantile", "expected a function" }, uq.distribution, {})
-- an order above what 3 distinct values carry
refused({ "order", "at most 2" }, uq.pce, function(v) return v end, { uq.empirical { 1, 2, 4 } },
        { order = 3 })
print("distributions: all checks passed")
