-- distributions.lua - each distribution against its closed forms: the mean
-- and variance of 3 x 10^5 draws within 5 standard errors of them, quantiles
-- within their order-statistic intervals at 99.9% (closed-form quantiles:
-- gamma(1, theta) is exponential, beta(2, 1) has CDF x^2), the germ value
-- of a physical value back to it, and a PCE of y = x that gives the mean
-- and variance to 1e-10 (each germ has its own polynomials, so y = x is of
-- degree 1 in it: by projection on the 2-point Gauss rule of the germ, and
-- by regression, and by the default method auto, which also has the mean
-- of y = x^2 to 1e-10). Empirical distributions (from an array and from a CSV
-- column) have the data's moments, a tabulated one those of its
-- piecewise-linear quantile function, summed here from the table. Truncated
-- normals 8.5 to 9 and 30 to 31 sigmas out have the moments of numerical
-- integration, and their draws stay within their bounds. Under the
-- sanitizers (MAVUQ_SANITIZED) the same checks run on 10^5 draws.
local check = require "check"
local refused = check.refused
local N = os.getenv("MAVUQ_SANITIZED") and 100000 or 300000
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
-- truncated normals far in a tail, where Phi(b) - Phi(a) is 0 in double or
-- cancels: their mean and variance by adaptive Simpson sums of the density
-- relative to the near bound, exp(-(z - c)(z + c) / 2), the variance about
-- the mean in a second sum
local function simpson(f, a, b)
  local function step(a, b, fa, fm, fb, whole, eps, depth)
    local m = (a + b) / 2
    local lm, rm = (a + m) / 2, (m + b) / 2
    local flm, frm = f(lm), f(rm)
    local left, right = (m - a) / 6 * (fa + 4 * flm + fm), (b - m) / 6 * (fm + 4 * frm + fb)
    local delta = left + right - whole
    if depth == 0 or math.abs(delta) <= 15 * eps then return left + right + delta / 15 end
    return step(a, m, fa, flm, fm, left, eps / 2, depth - 1) +
           step(m, b, fm, frm, fb, right, eps / 2, depth - 1)
  end
  local fa, fm, fb = f(a), f((a + b) / 2), f(b)
  local whole = (b - a) / 6 * (fa + 4 * fm + fb)
  return step(a, b, fa, fm, fb, whole, 1e-15 * math.abs(whole), 30)
end
local function tail_moments(mu, sigma, lo, hi)
  local a, b = (lo - mu) / sigma, (hi - mu) / sigma
  local c = a > 0 and a or b < 0 and b or 0
  local g = function(z) return math.exp(-0.5 * (z - c) * (z + c)) end
  local z0 = simpson(g, a, b)
  local m = simpson(function(z) return (z - c) * g(z) end, a, b) / z0
  local v = simpson(function(z) return (z - c - m) ^ 2 * g(z) end, a, b) / z0
  return (c == a and lo or c == b and hi or mu) + sigma * m, sigma * sigma * v
end
for _, bounds in ipairs { { 0, 1, 8.5, 9 }, { 2, 0.5, 2 - 0.5 * 31, 2 - 0.5 * 30 } } do
  local mean, var = tail_moments(table.unpack(bounds))
  cases[#cases + 1] = { uq.truncnormal(bounds[1], bounds[2], bounds[3], bounds[4], "x"), mean, var }
end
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
  if x.kind == "truncnormal" then -- every draw within the bounds
    local low, high = math.huge, -math.huge
    for _, y in ipairs(r:sample("y")) do low, high = math.min(low, y), math.max(high, y) end
    assert(low >= x.lo and high <= x.hi, string.format("%s: draws in [%.17g, %.17g]", what, low,
                                                       high))
  end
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
  -- the default method, which chooses its polynomials: y = x and y = x^2 exactly
  local chosen = uq.pce(function(v) return { v, v * v } end, { x }, { samples = 40 })
  assert(chosen.method == "auto", tostring(chosen))
  local cm, cv = chosen:mean("y"), chosen:var("y")
  check.near(cm[1], mean, 1e-10 * (1 + math.abs(mean)), what .. ": auto's mean of x")
  check.near(cv[1], var, 1e-10 * var, what .. ": auto's variance of x")
  check.near(cm[2], var + mean * mean, 1e-10 * (var + mean * mean), what .. ": auto's mean of x^2")
end
-- refusals, naming the parameter and the value
refused({ "uq.beta", "alpha", "got 0" }, uq.beta, 0, 1)
refused({ "uq.beta", "b", "> a = 2", "got 1" }, uq.beta, 1, 1, 2, 1)
refused({ "uq.gamma", "theta", "got -1" }, uq.gamma, 1, -1)
refused({ "uq.triangular", "c", "[0, 3]", "got 5" }, uq.triangular, 0, 5, 3)
refused({ "uq.truncnormal", "hi", "> lo = 1", "got 0" }, uq.truncnormal, 0, 1, 1, 0)
refused({ "uq.weibull", "k", "got nan" }, uq.weibull, 0 / 0, 1)
-- a variance double precision cannot hold is refused naming the constructor's parameters
refused({ "uq.gamma: k, theta:", "variance > 0", "got 2, 1e-200", "variance 0" }, uq.gamma, 2,
        1e-200)
refused({ "uq.weibull: k, lambda:", "variance > 0", "got 1e+200, 1" }, uq.weibull, 1e200, 1)
refused({ "uq.beta: alpha, beta, a, b:", "variance > 0", "got 1e+308, 1e+308, 0, 1" }, uq.beta,
        1e308, 1e308)
refused({ "uq.beta: alpha, beta, a, b:", "a spread that double precision resolves",
          "got 1e+150, 1e+150, 0, 1" }, uq.beta, 1e150, 1e150)
-- a Weibull of large k: the variance lambda^2 pi^2 / (6 k^2) (1 + O(1/k)), its logarithm Gumbel
check.near(uq.weibull(1e8, 2).var, 4 * math.pi ^ 2 / 6e16, 1e-7 * 4 * math.pi ^ 2 / 6e16,
           "weibull(1e8, 2): variance")
-- a truncated normal beyond what double precision resolves, and only there
refused({ "uq.truncnormal: mu, sigma, lo, hi:", "variance > 0", "got 0, 1, 1e+200, 1e+201" },
        uq.truncnormal, 0, 1, 1e200, 1e201)
refused({ "uq.truncnormal: mu, sigma, lo, hi:", "a spread that double precision resolves" },
        uq.truncnormal, 0, 1, 1e10, 1e10 + 1e-5)
check.near(uq.truncnormal(0, 1, 1000, math.huge).var, 1e-6 - 6e-12 + 5e-17, 1e-20,
           "truncnormal(0, 1, 1000, inf): variance 1/a^2 - 6/a^4 + 50/a^6")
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
