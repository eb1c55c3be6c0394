-- sensitivity.lua - Sobol indices against the Ishigami function's
-- analytic values (check.ishigami): a PCE's first, total and second-order
-- (pairwise) indices, and pick-freeze estimates with their intervals.
local check = require "check"
local ish = check.ishigami()
local ishigami, inputs, S1, S2, S13 = ish.f, ish.inputs, ish.S1, ish.S2, ish.S13

local p = uq.pce(ishigami, inputs, { order = 12, samples = 1500, design = "sobol" })
local S = p:sobol("y")
check.near(S.first.x1, S1, 1e-4, "S1")
check.near(S.first.x2, S2, 1e-4, "S2")
check.near(S.first.x3, 0, 1e-4, "S3")
check.near(S.total.x3, S13, 1e-4, "ST3 = S13")
check.near(S.second.x1.x3, S13, 1e-4, "S13")
assert(S.second.x3.x1 == S.second.x1.x3, "second-order indices are symmetric")
check.near(S.second.x1.x2, 0, 1e-4, "S12")
check.near(S.second.x2.x3, 0, 1e-4, "S23")
assert(S.second.x1.x1 == nil, "no index of an input with itself")
-- the shares add up: first + second = 1 (no third-order term in Ishigami)
check.near(S.first.x1 + S.first.x2 + S.first.x3 + S.second.x1.x2 + S.second.x1.x3
           + S.second.x2.x3, 1, 1e-4, "first and second orders add up to 1")
-- a series: arrays over time
local series = uq.pce(function(x1, x2, x3) return { ishigami(x1, x2, x3), x1 * x3 } end, inputs,
                      { order = 4, samples = 200 })
local Ss = series:sobol("y")
assert(#Ss.second.x1.x3 == 2 and Ss.second.x1.x3[2] > 0.99, "x1 x3 is all interaction")
-- Monte Carlo has no surrogate to read them from
assert(not pcall(uq.montecarlo(ishigami, inputs, { samples = 10 }).sobol, nil, "y"))
print(string.format("sensitivity: S13 = %.6f (analytic %.6f); all checks passed",
                    S.second.x1.x3, S13))

-- pick-freeze (Saltelli 2010, Jansen), without a surrogate: over 100
-- independent estimates, the 95% bootstrap intervals cover the analytic
-- indices at least 88 times each (Binomial(100, 0.95) is below 88 with
-- probability 4e-4)
local truth = { first = { x1 = S1, x2 = S2, x3 = 0 }, total = { x1 = S1 + S13, x2 = S2, x3 = S13 } }
local covered = { first = {}, total = {} }
local REPS = 100
for rep = 1, REPS do
  local est = uq.sobol(ishigami, inputs, { samples = 1000, seed = rep, bootstrap = 200 }).y
  assert(est.evaluations == 5000, "(d + 2) n evaluations")
  for _, kind in ipairs { "first", "total" } do
    for name, want in pairs(truth[kind]) do
      local lo, hi = est.lo[kind][name], est.hi[kind][name]
      covered[kind][name] = (covered[kind][name] or 0) + ((lo <= want and want <= hi) and 1 or 0)
    end
  end
end
print("sensitivity: pick-freeze 95% bootstrap coverage over " .. REPS .. ": " ..
      check.coverage(covered, 88, REPS, "pick-freeze"))
-- a large estimate is near the analytic values
local big = uq.sobol(ishigami, inputs, { samples = 50000, bootstrap = 0 }).y
check.near(big.first.x1, S1, 0.02, "pick-freeze S1")
check.near(big.total.x3, S13, 0.02, "pick-freeze ST3")
assert(big.lo == nil, "no interval without the bootstrap")
print("sensitivity: pick-freeze checks passed")
