-- distributions.lua - each distribution against its closed forms: the mean
-- and variance of 4 10^5 draws within 5 standard errors of them, quantiles
-- within their order-statistic intervals at 99.9% (closed-form quantiles:
-- gamma(1, theta) is exponential, beta(2, 1) has CDF x^2), the germ value
-- of a physical value back to it, and a PCE of y = x that gives the mean
-- and variance (by projection on a high-level Gauss rule of its germ).
local check = require "check"
local refused = check.refused
local N = 400000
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
  local smooth = x.kind == "gamma" or x.kind == "weibull"
  check.near(p:mean("y"), mean, (smooth and 1e-10 or 1e-4) * (1 + math.abs(mean)),
             what .. ": a PCE's mean")
  check.near(p:var("y"), var, (smooth and 1e-8 or 1e-3) * var, what .. ": a PCE's variance")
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
print("distributions: all checks passed")
