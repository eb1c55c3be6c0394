-- refine.lua - a surrogate's probability refined by running its model
-- where the surrogate cannot tell the side of the threshold (r:probability
-- with refine =), against the standard normal's tail 1 - Phi(3) =
-- 1.3498980316301e-3 (tables of the normal distribution):
--   * y = exp(x1) + x2 / 10 from 20 runs: P(y > e^3) lies beyond every run;
--     the refinement runs the model near the limit state, within its
--     budget, and the refined interval covers 1 - Phi(3) to within the
--     small part x2 / 10 adds (the exact value is computed here by
--     quadrature of the normal density);
--   * y = 3 - (x1 + x2) / sqrt 2 (linear) from 20 runs, none of which fails:
--     one batch of 10 runs near the limit state, then settled (the exact
--     fit's refits agree), P(y < 0) = 1 - Phi(3) within its interval;
--   * the refined result holds the runs added and answers as any result;
--   * the quantile of the same output at level Phi(3), whose exact value
--     is the root of the exact tail above (bisection), refined from the
--     20 runs: its interval covers it;
--   * by default a probability of a result with its model refines itself
--     (budget: its runs), one without (loaded) does not, and its answer
--     beyond every run is cautioned (beyond = true), as an unrefined
--     quantile's is;
--   * refusals: a Monte Carlo result, a result without a model (loaded
--     from a file), a negative budget, a refined quantile of many q.
local check = require "check"
local refused = check.refused
local tail3 = 1.3498980316301e-3
local xs = { uq.normal(0, 1, "x1"), uq.normal(0, 1, "x2") }
local sanitized = os.getenv("MAVUQ_SANITIZED") ~= nil

-- the linear limit state: nothing to refine
local lin = uq.pce(function(a, b) return 3 - (a + b) / math.sqrt(2) end, xs, { samples = 20 })
local p, lo, hi, info = lin:probability("y", "<", 0, { refine = 100, batch = 10,
                                                       bootstrap = 20 })
assert(info.runs == 10 and info.refine == "settled", string.format("linear: %d runs, %s",
                                                                    info.runs, info.refine))
assert(lo <= tail3 and tail3 <= hi, string.format("linear: [%g, %g] misses %g", lo, hi, tail3))
assert(info.refined.samples == 30, "linear: the refined result holds the 30 runs")

-- exp(x1) + x2 / 10 > e^3: P = E over x2 of 1 - Phi(ln(e^3 - x2 / 10)), by a
-- midpoint sum of the normal density over x2 in [-8, 8]; 1 - Phi by the
-- continued fraction of the normal's upper tail (Lentz), exact far out
local function upper_tail(z)
  local f, c, d = z, z, 0
  for k = 1, 200 do
    local a = k
    d = z + a * d
    d = d == 0 and 1e-300 or 1 / d
    c = z + a / c
    local delta = c * d
    f = f * delta
    if math.abs(delta - 1) < 1e-15 then break end
  end
  return math.exp(-z * z / 2) / math.sqrt(2 * math.pi) / f
end
check.near(upper_tail(3), tail3, 1e-12, "the continued fraction at 3")
-- P(y > t) by the midpoint sum over x2
local function tail_above(t)
  local sum, steps = 0, 4000
  for i = 1, steps do
    local x2 = -8 + 16 * (i - 0.5) / steps
    local w = math.exp(-x2 * x2 / 2) / math.sqrt(2 * math.pi) * 16 / steps
    sum = sum + w * upper_tail(math.log(t - x2 / 10))
  end
  return sum
end
local exact = tail_above(math.exp(3))
local model = function(a, b) return math.exp(a) + b / 10 end
local few = uq.pce(model, xs, { samples = 20, seed = 3 })
local top = -math.huge
for _, v in ipairs(uq.montecarlo(model, xs, { samples = 20, design = "lhs", seed = 3 }):sample("y")) do
  top = math.max(top, v)
end
assert(top < math.exp(3), "the threshold lies beyond every run")
local budget = sanitized and 60 or 200
local q, qlo, qhi, qinfo = few:probability("y", ">", math.exp(3),
                                           { refine = budget, batch = 10, bootstrap = 20 })
assert(qinfo.runs > 0 and qinfo.runs <= budget, string.format("%d runs", qinfo.runs))
assert(qinfo.refined.samples == 20 + qinfo.runs, "the refined result holds the runs added")
print(string.format("exp(x1) + x2/10 > e^3: exact %.4e, refined %.4e [%.4e, %.4e] by %d runs "
                    .. "(%s)", exact, q, qlo, qhi, qinfo.runs, qinfo.refine))
if not sanitized then
  assert(qlo <= exact and exact <= qhi, string.format("refined: [%g, %g] misses %g", qlo, qhi,
                                                       exact))
end
-- the refined result answers as a result
local again = qinfo.refined:probability("y", ">", math.exp(3), { bootstrap = 0 })
check.near(again, q, 0.5 * q, "the refined result's own probability")

-- the quantile at level Phi(3): the root of P(y > t) = 1 - Phi(3)
local lo_t, hi_t = math.exp(2.5), math.exp(3.5)
for _ = 1, 60 do
  local mid = (lo_t + hi_t) / 2
  if tail_above(mid) > tail3 then lo_t = mid else hi_t = mid end
end
local q_exact = (lo_t + hi_t) / 2
local v, vlo, vhi, vinfo = few:quantile("y", 1 - tail3, { refine = budget, batch = 10,
                                                           bootstrap = 20 })
assert(vinfo.runs > 0 and vinfo.runs <= budget and vinfo.bootstrap == 20,
       string.format("the quantile: %d runs", vinfo.runs))
assert(vinfo.refined.samples == 20 + vinfo.runs, "the refined result holds the runs added")
print(string.format("the %.6f-quantile: exact %.4f, refined %.4f [%.4f, %.4f] by %d runs (%s)",
                    1 - tail3, q_exact, v, vlo, vhi, vinfo.runs, vinfo.refine))
if not sanitized then
  assert(vlo <= q_exact and q_exact <= vhi, string.format("refined quantile: [%g, %g] misses %g",
                                                          vlo, vhi, q_exact))
end

-- by default a result with its model refines itself, within its runs
local _, _, _, dinfo = few:probability("y", ">", math.exp(3), { batch = 10, bootstrap = 20 })
assert(dinfo.refine and dinfo.runs <= 20, "the default budget: the result's 20 runs")

-- refusals
local mc = uq.montecarlo(model, xs, { samples = 10 })
refused({ "probability", "refine", "Monte Carlo" }, mc.probability, mc, "y", ">", 1,
        { refine = 10 })
local path = os.tmpname()
few:save(path)
local loaded = uq.load(path)
os.remove(path)
refused({ "probability", "no model to run" }, loaded.probability, loaded, "y", ">", 5,
        { refine = 10 })
refused({ "probability", "refine" }, few.probability, few, "y", ">", 5, { refine = -1 })
refused({ "quantile", "refine", "one q in (0, 1)" }, few.quantile, few, "y", { 0.1, 0.9 },
        { refine = 10 })
local _, _, _, linfo = loaded:probability("y", ">", 5, { bootstrap = 20 })
assert(linfo.refine == nil, "a loaded result is not refined")
-- unrefined beyond every run: cautioned, in the table (and on stderr)
local _, _, _, binfo = loaded:probability("y", ">", math.exp(3), { bootstrap = 20 })
assert(binfo.beyond == true and linfo.beyond == nil, "beyond every run, and not")
local _, _, _, qbinfo = few:quantile("y", 0.9999, { refine = 0, bootstrap = 20 })
assert(qbinfo.beyond == true, "a quantile beyond every run")
print("refine: a linear state settled after one batch, refined beyond the runs, refusals named")
