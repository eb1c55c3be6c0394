-- bootstrap.lua - intervals of a PCE's moments and Sobol indices by the
-- bootstrap (the method refitted to resampled runs). Over 100 independent
-- PCEs of the Ishigami function (order 8, 400 runs each), the 95%
-- intervals cover the analytic indices at least 88 times each
-- (Binomial(100, 0.95) is below 88 with probability 4e-4), and the mean
-- and std's intervals cover theirs.
local check = require "check"
local refused = check.refused
local ish = check.ishigami()
local ishigami, inputs, V = ish.f, ish.inputs, ish.V
local S1, S2, S13 = ish.S1, ish.S2, ish.S13
local truth = { first = { x1 = S1, x2 = S2, x3 = 0 }, total = { x1 = S1 + S13, x2 = S2, x3 = S13 } }

-- Under the sanitizers (MAVUQ_SANITIZED, set by the build) 25 repetitions
-- run the same code for memory errors, and 19 coverings are asked
-- (Binomial(25, 0.95) is below 19 with probability 2e-4); the release
-- build runs the 100. The moments' intervals, on 20 repetitions (15
-- coverings asked, Binomial(20, 0.95) below with probability 3e-4), run on
-- 10 there (7 asked, 1e-3): their 80 refits a repetition were two thirds
-- of the test's time under the sanitizers.
local sanitized = os.getenv("MAVUQ_SANITIZED") ~= nil
local REPS, ENOUGH = sanitized and 25 or 100, sanitized and 19 or 88
local MOMENT_REPS, MOMENTS_ENOUGH = sanitized and 10 or 20, sanitized and 7 or 15
local covered = { first = {}, total = {}, mean = 0, std = 0 }
for rep = 1, REPS do
  local p = uq.pce(ishigami, inputs, { order = 8, samples = 400, seed = rep, design = "mc" })
  local S = p:sobol("y", { bootstrap = 25, seed = rep })
  for _, kind in ipairs { "first", "total" } do
    for name, want in pairs(truth[kind]) do
      local lo, hi = S.lo[kind][name], S.hi[kind][name]
      assert(lo <= hi and lo >= 0 and hi <= 1, "an interval within [0, 1]")
      covered[kind][name] = (covered[kind][name] or 0) + ((lo <= want and want <= hi) and 1 or 0)
    end
  end
  if rep <= MOMENT_REPS then -- the moments' intervals, on fewer repetitions
    local m, mlo, mhi = p:mean("y", { bootstrap = 40, seed = rep })
    local s, slo, shi = p:std("y", { bootstrap = 40, seed = rep })
    assert(mlo <= mhi and slo <= shi and slo >= 0, "ordered bounds, a std not below 0")
    covered.mean = covered.mean + ((mlo <= ish.mean and ish.mean <= mhi) and 1 or 0)
    covered.std = covered.std + ((slo <= math.sqrt(V) and math.sqrt(V) <= shi) and 1 or 0)
  end
end
print("bootstrap: PCE 95% interval coverage over " .. REPS .. ": "
      .. check.coverage(covered, ENOUGH, REPS, "PCE bootstrap")
      .. string.format("; mean %d and std %d of %d", covered.mean, covered.std, MOMENT_REPS))
assert(covered.mean >= MOMENTS_ENOUGH and covered.std >= MOMENTS_ENOUGH, "the moments' intervals")

-- refusals
local mc = uq.montecarlo(ishigami, inputs, { samples = 20 })
refused({ "mean", "bootstrap", "standard errors of its own" }, mc.mean, mc, "y", { bootstrap = 10 })
local series = uq.pce(function(x1, x2, x3) return { x1, x2 } end, inputs, { order = 1 })
refused({ "sobol", "bootstrap", "give a time t" }, series.sobol, series, "y", { bootstrap = 10 })
refused({ "sobol", "bootstrap", "got 1" }, series.sobol, series, "y", 1, { bootstrap = 1 })
refused({ "sobol", "no option 'replicates'" }, series.sobol, series, "y", 1, { replicates = 9 })
local quad = uq.pce(ishigami, inputs, { order = 2, design = "tensor" })
refused({ "sobol", "quadrature" }, quad.sobol, quad, "y", { bootstrap = 10 })
print("bootstrap: all checks passed")
