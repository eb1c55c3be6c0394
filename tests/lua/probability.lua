-- probability.lua - failure probabilities against independent facts: a
-- linear limit state in normal inputs, y = 3 + x1 + 2 x2 > 3 + beta sqrt(5),
-- has P = Phi(-beta); the sum of two uniforms on [0, 1] exceeds T with
-- P = (2 - T)^2 / 2; Wilson's interval of 0 successes in 10 at 95% is
-- [0, z^2 / (10 + z^2)].
local check = require "check"
local refused = check.refused
local x1, x2 = uq.normal(0, 1, "x1"), uq.normal(0, 1, "x2")
local function f(a, b) return 3 + a + 2 * b end
local tail = { [1.2815515655446004] = 0.1, [3] = 1.3498980316300946e-3,
               [4.753424308822899] = 1e-6 }
local p = uq.pce(f, { x1, x2 }, { order = 1 })
local mc = uq.montecarlo(f, { x1, x2 }, { samples = 4000 })
for beta, P in pairs(tail) do
  local T = 3 + beta * math.sqrt(5)
  local v, lo, hi, info = p:probability("y", ">", T)
  assert(lo <= P and P <= hi, string.format("beta %g: [%g, %g] misses %g (%s)", beta, lo, hi, P,
                                            info.method))
  assert(info.validation and info.validation < 1e-12, "the validation error beside")
  if P < 1e-4 then
    assert(info.method == "importance sampling", info.method)
    assert(math.abs(v / P - 1) < 0.1, string.format("P = %g, want %g within 10%%", v, P))
    check.near(info.beta, beta, 1e-6, "the design point's distance")
    check.near(info.design_point.x1, beta / math.sqrt(5), 1e-6, "design point x1")
    check.near(info.design_point.x2, 2 * beta / math.sqrt(5), 1e-6, "design point x2")
    print(string.format("probability: P = %.4g by importance sampling (%d draws), exact %.4g",
                        v, info.draws, P))
  else
    assert(info.method == "draws", info.method)
  end
end
-- the other side, and Monte Carlo's Wilson interval
local v, lo, hi = p:probability("y", "<", 3 - 1.2815515655446004 * math.sqrt(5))
assert(lo <= 0.1 and 0.1 <= hi, "below")
local m, mlo, mhi, minfo = mc:probability("y", ">", 3 + 1.2815515655446004 * math.sqrt(5))
assert(minfo.method == "samples" and minfo.draws == 4000 and mlo <= 0.1 and 0.1 <= mhi,
       string.format("Monte Carlo: [%g, %g]", mlo, mhi))
local zero = uq.montecarlo(function(u) return u end, { uq.uniform(0, 1, "u") }, { samples = 10 })
local z0, zlo, zhi = zero:probability("y", ">", 5)
local z = 1.959963984540054
assert(z0 == 0 and zlo == 0, "none above")
check.near(zhi, z * z / (10 + z * z), 1e-12, "Wilson's upper bound of 0 in 10")
-- uniform inputs: the design point in standard normal space
local a, b = uq.uniform(0, 1, "a"), uq.uniform(0, 1, "b")
local sum = uq.pce(function(x, y) return x + y end, { a, b }, { order = 1 })
for _, T in ipairs { 1.9, 1.99 } do
  local s, slo, shi, sinfo = sum:probability("y", ">", T)
  local P = (2 - T) ^ 2 / 2
  assert(slo <= P and P <= shi, string.format("T %g: [%g, %g] misses %g (%s)", T, slo, shi, P,
                                              sinfo.method))
end
-- a quadrature's nodes are no sample: its interval is the draws' alone
local quad = uq.pce(f, { x1, x2 }, { order = 1, design = "tensor", method = "pce_projection" })
local _, qlo, qhi, qinfo = quad:probability("y", ">", 3 + 1.2815515655446004 * math.sqrt(5))
assert(qinfo.bootstrap == 0 and qlo == qinfo.draws_lo and qhi == qinfo.draws_hi,
       "a quadrature's interval, the draws' alone")
refused({ "probability", "bootstrap", "got 1" }, p.probability, p, "y", ">", 1, { bootstrap = 1 })
refused({ "probability", "comparison", "expected \"<\" or \">\"", "got \"=\"" }, p.probability,
        p, "y", "=", 1)
refused({ "probability", "threshold", "got string" }, p.probability, p, "y", ">", "high")
refused({ "probability", "ci", "got 2" }, p.probability, p, "y", ">", 1, { ci = 2 })
print("probability: all checks passed")
