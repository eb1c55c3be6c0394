-- parametric.lua - parametric uncertainty beside the gust: the mass and the
-- rotors' thrust coefficient k_f of the AR Drone 2 uncertain (normal, 5 %
-- standard deviation), the controller designed on the nominal values, the
-- seed's mission at v = 1 m/s, phi_max = 30 deg with the six-germ gust of
-- Eq. 27. A PCE (order 2 on 300 LHS runs) gives the total Sobol index of
-- every input for the five indexes of Table 2: which source dominates.
--
--   mavuq scenarios/parametric.lua [quick] [out=DIR]
--
-- "quick" uses order 1 on 40 runs and checks that the indices are
-- consistent (0 <= S <= ST <= 1); ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local dir = seed.out_dir()
local order, runs = 2, 300
if quick then order, runs = 1, 40 end

local s = uq.scenario {
  plant = uq.plant.quadrotor { preset = "ardrone2", mass = uq.normal(0.429, 0.02145, "mass"),
                               k_f = uq.normal(8.050e-6, 0.4025e-6, "k_f") },
  controller = uq.controller.mpc { phi_max = 30 },
  disturbance = seed.gust(),
  waypoints = seed.waypoints, speed = 1,
}
local p = s:pce { order = order, samples = runs, seed = 1, outputs = {} }
local names = {}
for k, i in ipairs(s:inputs()) do names[k] = i.name end

local csv_path = dir .. "/parametric.csv"
local csv = assert(io.open(csv_path, "w"))
csv:write("metric,mean,std,loo," .. table.concat(names, ","), "\n")
print(string.format("total Sobol indices, PCE order %d on %d LHS runs (mass and k_f 5 %% uncertain, "
                    .. "controller designed on the nominal vehicle)", order, runs))
print(string.format("  %-16s %10s %10s   %s", "index", "mean", "std", table.concat(names, "    ")))
for k, m in ipairs(seed.metrics) do
  local S = p:sobol(m)
  local row, best, bv = {}, nil, -1
  for _, n in ipairs(names) do
    local f, t = S.first[n], S.total[n]
    seed.check(f >= -1e-9 and f <= t + 1e-9 and t <= 1 + 1e-9,
               string.format("%s: S = %g, ST = %g for %s", m, f, t, n))
    row[#row + 1] = string.format("%.3f", t)
    if t > bv then best, bv = n, t end
  end
  print(string.format("  %-16s %10.4f %10.4f   %s   -> %s dominates", seed.metric_labels[k],
                      p:mean(m), p:std(m), table.concat(row, "  "), best))
  csv:write(string.format("%s,%.6g,%.6g,%.4g,%s\n", m, p:mean(m), p:std(m), p:loo(m),
                          table.concat(row, ",")))
end
csv:close()
seed.check(seed.check_file(csv_path, "metric,mean,std,loo,mass,k_f,xi1") == 6, "five metrics")
print("table written to " .. csv_path)
