-- paper_cost.lua - the seed's Table 3 measured here on the same job: PCE
-- (300 simulations, the fit of the seed's five signals r_x, r_y, r_z, F and
-- phi at every output time (its Eqs. 22-26), then 1000 evaluations of the
-- surrogate) against Monte Carlo (1000 simulations of the same signals),
-- wall-clock, next to the seed's MATLAB/Simulink figures (255 s and 6035 s).
--
--   mavuq scenarios/paper_cost.lua [quick] [threads=N] [out=DIR]
--
-- "quick" uses 40 PCE runs (order 2), 100 evaluations and 100 Monte Carlo
-- runs; ctest runs it so, and checks the runs and the table, not the times:
-- at that size the two cost about the same, and a test never asserts a
-- wall time. The full study checks that the PCE costs less.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local threads = tonumber(seed.setting("threads", "0"))
local dir = seed.out_dir()
local pce_runs, order, evals, mc_runs = 300, 3, 1000, 1000
if quick then pce_runs, order, evals, mc_runs = 40, 2, 100, 100 end

local s = seed.scenario(1, 30)
local signals = { "rx", "ry", "rz", "thrust_cmd", "phi_cmd" }
local t0 = uq.clock()
local p = s:pce { order = order, samples = pce_runs, seed = 1, threads = threads,
                  outputs = signals }
local t_fit = uq.clock()
math.randomseed(3)
local function gauss() return math.sqrt(-2 * math.log(1 - math.random())) * math.cos(2 * math.pi * math.random()) end
for _ = 1, evals do
  p:eval { gauss(), gauss(), gauss(), gauss(), gauss(), gauss() }
end
local t_pce = uq.clock()
local mc = s:montecarlo { samples = mc_runs, seed = 2, threads = threads, outputs = signals }
local t_mc = uq.clock()

local pce, mcs = t_pce - t0, t_mc - t_pce
print(string.format("Table 3: cost of the seed's study (v = 1 m/s, phi_max = 30 deg, r_x, r_y, r_z, "
                    .. "F, phi recorded, %s threads)", threads == 0 and "all" or tostring(threads)))
print(string.format("  %-52s %10s %10s", "", "seed [s]", "mavuq [s]"))
print(string.format("  %-52s %10d %10.2f", string.format("PCE: %d runs + fit (%.2f s) + %d evaluations",
                    pce_runs, t_fit - t0, evals), seed.cost.pce, pce))
print(string.format("  %-52s %10d %10.2f", string.format("MC: %d runs", mc_runs), seed.cost.mc, mcs))
print(string.format("  %-52s %10.1f %10.1f", "ratio MC / PCE", seed.cost.mc / seed.cost.pce, mcs / pce))
local f = assert(io.open(dir .. "/paper_cost.csv", "w"))
f:write("method,runs,seconds,seed_seconds\n")
f:write(string.format("pce,%d,%.4f,%d\nmc,%d,%.4f,%d\n", pce_runs, pce, seed.cost.pce, mc_runs, mcs,
                      seed.cost.mc))
f:close()
seed.check(seed.check_file(dir .. "/paper_cost.csv", "method,runs,seconds,seed_seconds") == 3,
           "two methods")
print("table written to " .. dir .. "/paper_cost.csv")
seed.check(p.done == pce_runs and mc.done == mc_runs, "runs failed")
seed.check(quick or pce < mcs, string.format("PCE took %.2f s, MC %.2f s", pce, mcs))
