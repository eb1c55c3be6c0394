-- ak_mcs.lua - a Kriging's probability refined by its own prediction
-- variance (AK-MCS, Echard, Gayton and Lemaire 2011) and a Kriging
-- enriched where that variance is largest, against independent facts:
--   * the four-branch series system (four_branch.lua: P = 4.4573315e-3 by
--     polar integration) from 20 LHS runs: the refinement judges by the
--     variance, every model call (the engine's probes included) is
--     counted and at most 150, its interval covers P, and the refined
--     Kriging's probability from 10^6 fresh draws is within 5% of P (the
--     refinement's 10^5 draws alone have a standard error of 4.7%, so the
--     surrogate's accuracy is read on more draws than it was refined on);
--   * a linear limit state at beta = 4, P = Phi(-4) = 3.16712418331e-5
--     (tables of the normal distribution), by a Kriging of linear trend
--     from 20 runs: found by importance sampling around the design point,
--     within 5% of Phi(-4) in at most 150 calls;
--   * r:enrich{ where = "variance" }: the first point added has a larger
--     prediction variance, before it is added, than every one of the
--     design's next points, and the largest variance over 2000 new points
--     falls below that of the plain enrichment of as many runs; a PCE is
--     refused naming where.
-- Under the sanitizers (MAVUQ_SANITIZED) the draws are fewer and the
-- accuracy asked for wider.
package.path = arg[0]:gsub("[^/]*$", "") .. "?.lua;" .. package.path
local check = require "check"
local fb = require "four_branch"
local sanitized = os.getenv("MAVUQ_SANITIZED") ~= nil
local pool = sanitized and 20000 or 100000
local fresh, within = sanitized and 200000 or 1000000, sanitized and 0.1 or 0.05

-- the four-branch system
local calls = 0
local function branches(a, b)
  calls = calls + 1
  return fb.g(a, b)
end
local r = uq.pce(branches, fb.inputs, { method = "kriging", samples = 20, design = "lhs", seed = 1 })
local p, lo, hi, info = r:probability("y", "<", 0, { refine = 128, batch = 10, draws = pool })
local again = info.refined:probability("y", "<", 0, { refine = 0, bootstrap = 0, draws = fresh })
print(string.format("four-branch: exact %.4e, AK-MCS %.4e [%.4e, %.4e] on %d draws (%s, min U %.3g), "
                    .. "its Kriging on %d draws %.4e (%+.1f%%), %d runs, %d model calls", fb.exact,
                    p, lo, hi, pool, info.refine, info.min_u, fresh, again,
                    100 * (again / fb.exact - 1), info.refined.samples, calls))
assert(info.judge == "variance", "four-branch: judged by " .. tostring(info.judge))
assert(info.refine ~= "settled" or info.min_u >= 2, "settled with a draw of U below 2")
assert(calls <= 150, "four-branch: " .. calls .. " model calls")
assert(lo <= fb.exact and fb.exact <= hi, "four-branch: the interval misses P")
assert(math.abs(again / fb.exact - 1) <= within, "four-branch: " .. again .. " vs " .. fb.exact)

-- the linear limit state at beta = 4
local phi4, lin_calls = 3.16712418331e-5, 0
local function linear(a, b)
  lin_calls = lin_calls + 1
  return 4 - (a + b) / math.sqrt(2)
end
local lin = uq.pce(linear, fb.inputs, { method = "kriging", trend = "linear", samples = 20,
                                        design = "lhs", seed = 1 })
local q, qlo, qhi, qinfo = lin:probability("y", "<", 0, { refine = 128, batch = 10, draws = pool })
print(string.format("beta = 4: exact %.4e, AK-MCS %.4e [%.4e, %.4e] by %s (%s), %d model calls",
                    phi4, q, qlo, qhi, qinfo.method, qinfo.refine, lin_calls))
assert(qinfo.judge == "variance" and qinfo.method == "importance sampling", qinfo.method)
assert(lin_calls <= 150, "beta = 4: " .. lin_calls .. " model calls")
assert(math.abs(q / phi4 - 1) <= within, "beta = 4: " .. q .. " vs " .. phi4)

-- enrichment where the prediction variance is largest
local xs = { uq.normal(0, 1, "x1"), uq.uniform(-1, 1, "x2") }
local function f(a, b) return math.sin(2 * a) + b * b + a * b end
local base = uq.pce(f, xs, { method = "kriging", samples = 15, design = "sobol", seed = 1 })
local by_variance = base:enrich { samples = 10, where = "variance" }
local by_design = base:enrich { samples = 10 }
assert(by_variance.samples == 25 and by_design.samples == 25, "25 runs each")
local function variances(res, pts)
  local _, v = res:eval(pts, { variance = true })
  local most = 0
  for i = 1, #v do most = math.max(most, v[i].y) end
  return v, most
end
local first = variances(base, { by_variance:points()[16] })[1].y
local _, design_most = variances(base, { table.unpack(by_design:points(), 16, 25) })
local new = uq.montecarlo(f, xs, { samples = 2000, seed = 7 }):points()
local _, after_variance = variances(by_variance, new)
local _, after_design = variances(by_design, new)
print(string.format("enrich: first point's variance %.4g vs the design's next %.4g; largest "
                    .. "variance on 2000 points after 10 runs %.4g (variance) vs %.4g (design)",
                    first, design_most, after_variance, after_design))
assert(first > design_most, "the first point added is not the least sure")
assert(after_variance < after_design, "the variance enrichment leaves a larger variance")
local pce = uq.pce(f, xs, { samples = 15 })
check.refused({ "enrich: where", "\"variance\"", "prediction variance", "got auto" },
              pce.enrich, pce, { samples = 3, where = "variance" })
check.refused({ "enrich: where", "expected one of", "got 'near'" }, base.enrich, base,
              { samples = 3, where = "near" })
