-- tails.lua - the closed loop's tails by the default method, refined by
-- running the model (r:probability's default refinement): for r_x at t = 3 s and
-- 7 s and the RMSE of r_x over the seed's mission (v = 1 m/s, phi_max =
-- 30 deg, Eq. 27's gust), the probability of exceeding the 0.99 and
-- 0.999 quantiles of a 10 000-run Monte Carlo, from 300 LHS runs and at
-- most 300 more, beside Monte Carlo's Wilson interval. Prints, for each,
-- the surrogate's answer (its default interval: 200 refits and the local
-- error) before (refine = 0) and after the refinement, the runs it added
-- and whether the refined answer lies in Monte Carlo's interval and
-- Monte Carlo's answer in the refined interval. Asserts nothing.
--
--   mavuq bench/tails.lua [mc=10000] [runs=300] [budget=300]

package.path = (arg[0]:match("^(.*/)") or "./") .. "../scenarios/?.lua;" .. package.path
local seed = require "seed"
local mc_runs = tonumber(seed.setting("mc", "10000"))
local runs = tonumber(seed.setting("runs", "300"))
local budget = tonumber(seed.setting("budget", "300"))
uq.quiet(true)
io.stdout:setvbuf("line")

local s = seed.scenario(1, 30)
local t0 = uq.clock()
local mc = s:montecarlo { samples = mc_runs, seed = 2, outputs = { "rx", "rmse_x" } }
print(string.format("Monte Carlo: %d runs in %.1f s", mc_runs, uq.clock() - t0))
t0 = uq.clock()
local p = s:surrogate { samples = runs, seed = 1, outputs = { "rx", "rmse_x" } }
print(string.format("auto on %d LHS runs in %.1f s", runs, uq.clock() - t0))
print(string.format("%-8s %5s  %-28s  %-28s  %-28s %5s  %s", "output", "q", "Monte Carlo",
                    "surrogate", "refined", "runs", "in MC's interval"))
local inside, total = 0, 0
for _, c in ipairs { { "rx", 3 }, { "rx", 7 }, { "rmse_x" } } do
  for _, q in ipairs { 0.99, 0.999 } do
    local name, t = c[1], c[2]
    local threshold = t and mc:quantile(name, q, t) or mc:quantile(name, q)
    local m, mlo, mhi = mc:probability(name, ">", threshold, t)
    local a, alo, ahi = p:probability(name, ">", threshold, t, { refine = 0 })
    t0 = uq.clock()
    local r, rlo, rhi, info = p:probability(name, ">", threshold, t, { refine = budget })
    local ok = r >= mlo and r <= mhi
    inside, total = inside + (ok and 1 or 0), total + 1
    print(string.format("%-8s %5.3f  %.2e [%.2e, %.2e]  %.2e [%.2e, %.2e]  %.2e [%.2e, %.2e] "
                        .. "%5d  %s, MC's in it: %s (%s, %.0f s)", name .. (t and "@" .. t or ""),
                        q, m, mlo, mhi, a, alo, ahi, r, rlo, rhi, info.runs, ok and "yes" or "no",
                        (m >= rlo and m <= rhi) and "yes" or "no", info.refine, uq.clock() - t0))
  end
end
print(string.format("refined within Monte Carlo's 95%% interval: %d of %d, from %d runs and at "
                    .. "most %d more each", inside, total, runs, budget))
