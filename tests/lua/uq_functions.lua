-- PCE and Monte Carlo on Lua functions, against known values: a linear
-- Gaussian model, the Ishigami benchmark, the lognormal mean, the 1/sqrt(N)
-- decay of Monte Carlo's standard error, and PCE against Monte Carlo.

local check = require "check"
local near = check.near

local function near(got, want, tol, what)
  assert(math.abs(got - want) <= tol,
         string.format("%s: got %.10g, want %.10g (tol %g)", what, got, want, tol))
end

-- y = a'xi + b with standard normal xi: mean b, variance |a|^2, S_i = a_i^2/|a|^2
local a = { 2, -1, 0.5 }
local xs = { uq.normal(0, 1, "x1"), uq.normal(0, 1, "x2"), uq.normal(0, 1, "x3") }
local lin = function(x1, x2, x3) return 4 + a[1] * x1 + a[2] * x2 + a[3] * x3 end
local r = uq.pce(lin, xs, { order = 1, samples = 20 })
local norm2 = a[1] ^ 2 + a[2] ^ 2 + a[3] ^ 2
near(r:mean("y"), 4, 1e-10, "linear mean")
near(r:var("y"), norm2, 1e-10, "linear variance")
local S = r:sobol("y")
for i = 1, 3 do
  near(S.first["x" .. i], a[i] ^ 2 / norm2, 1e-10, "S" .. i)
  near(S.total["x" .. i], a[i] ^ 2 / norm2, 1e-10, "ST" .. i)
end
assert(r:loo("y") < 1e-20, "an exact fit has no leave-one-out error")
-- a normal(mu, sigma) input is mu + sigma xi: the same model in physical units
local r2 = uq.pce(function(u) return 3 * u end, { uq.normal(1, 0.5) }, { order = 1 })
near(r2:mean("y"), 3, 1e-12, "3 u mean")
near(r2:std("y"), 1.5, 1e-12, "3 u std")

-- projection on quadrature designs: exact for a polynomial of the order
for _, design in ipairs { "tensor", "smolyak" } do
  local q = uq.pce(function(x1, x2, x3) return 1 + x1 * x2 + x3 ^ 2 end, xs,
                   { order = 2, design = design })
  near(q:mean("y"), 2, 1e-12, design .. " mean")          -- E[x3^2] = 1
  near(q:var("y"), 1 + 2, 1e-12, design .. " variance")   -- var(x1 x2) + var(x3^2)
  near(q:sobol("y").total.x1, 1 / 3, 1e-12, design .. " ST1")
end

-- Ishigami, a = 7, b = 0.1, uniform on [-pi, pi]
local pi = math.pi
local u = { uq.uniform(-pi, pi, "x1"), uq.uniform(-pi, pi, "x2"), uq.uniform(-pi, pi, "x3") }
local ishigami = function(x1, x2, x3)
  return math.sin(x1) + 7 * math.sin(x2) ^ 2 + 0.1 * x3 ^ 4 * math.sin(x1)
end
local ish = uq.pce(ishigami, u, { order = 12, samples = 2000, seed = 3 })
S = ish:sobol("y")
near(ish:mean("y"), 3.5, 1e-3, "Ishigami mean")
near(ish:var("y"), 13.8446, 1e-3 * 13.8446, "Ishigami variance")
near(S.first.x1, 0.3139, 1e-3, "Ishigami S1")
near(S.first.x2, 0.4424, 1e-3, "Ishigami S2")
near(S.first.x3, 0, 1e-3, "Ishigami S3")
near(S.total.x1, 0.5576, 1e-3, "Ishigami ST1")
near(S.total.x3, 0.2437, 1e-3, "Ishigami ST3")
print(string.format("Ishigami: order 12, 2000 LHS samples, %d terms, LOO %.2e", ish.nterms,
                    ish:loo("y")))

-- lognormal: E[exp(s xi)] = exp(s^2 / 2), approached as the order grows
local s = 0.5
local last = math.huge
for _, order in ipairs { 2, 4, 6, 8 } do
  local e = uq.pce(function(x) return math.exp(s * x) end, { uq.normal(0, 1) },
                   { order = order, samples = 60 })
  local err = math.abs(e:mean("y") - math.exp(s * s / 2))
  assert(err < last, "the error grows with the order: " .. err .. " at order " .. order)
  last = err
end
assert(last < 1e-6, "order 8 error " .. last)
local ln = uq.pce(function(x) return x end, { uq.lognormal(0, s) }, { order = 8, samples = 60 })
near(ln:mean("y"), math.exp(s * s / 2), 1e-6, "lognormal input mean")

-- Monte Carlo: the standard error shrinks like 1/sqrt(N); PCE within 3 SE
local se = {}
for _, n in ipairs { 1000, 16000 } do
  local mc = uq.montecarlo(ishigami, u, { samples = n, seed = 11 })
  local m, e = mc:mean("y")
  se[#se + 1] = e
  assert(math.abs(m - ish:mean("y")) < 3 * e, string.format("MC mean %g vs PCE %g, SE %g", m,
                                                             ish:mean("y"), e))
  local sd, e_sd = mc:std("y")
  assert(math.abs(sd - math.sqrt(ish:var("y"))) < 3 * e_sd, "MC std vs PCE std")
end
near(se[1] / se[2], 4, 0.4, "SE ratio for 16x the samples")

-- quantiles: of a standard normal output, by surrogate sampling and by MC
local g = uq.pce(function(x) return x end, { uq.normal(0, 1) }, { order = 1 })
near(g:quantile("y", 0.975), 1.959964, 0.05, "PCE 97.5 % quantile")
near(g:quantile("y", 0.5), 0, 0.03, "PCE median")
local gm = uq.montecarlo(function(x) return x end, { uq.normal(0, 1) }, { samples = 20000 })
near(gm:quantile("y", 0.975), 1.959964, 0.05, "MC 97.5 % quantile")

-- array outputs: each element is an output over an index
local arr = uq.pce(function(x1, x2) return { x1, x1 * x2, 7 } end, { xs[1], xs[2] }, { order = 2 })
local means, vars = arr:mean("y"), arr:var("y")
near(means[3], 7, 1e-12, "constant element")
near(vars[2], 1, 1e-10, "var(x1 x2)")
near(arr:var("y", 1), 1, 1e-10, "element 1 by index")
print("uq_functions.lua: all checks passed")
