-- kriging_closed_loop_export.lua SCENARIOS DIR - the closed-loop data of
-- tests/kriging_openturns.py: the seed's scenario (scenarios/seed.lua,
-- v = 1 m/s, phi_max = 30 deg, its six normal germs of the gust) flown by
-- mavuq, its metric RMSE(r_x) at 120 LHS runs (the fit) and at 1000
-- random runs of another seed (the new points; 250 under the sanitizers,
-- MAVUQ_SANITIZED, where the runs cost 4 times more and the comparison is
-- the release build's), written as
-- DIR/closed_loop_samples.csv and DIR/closed_loop_new.csv: a row a run,
-- its germ point and the metric.
local scenarios, dir = arg[1], arg[2]
assert(scenarios and dir, "usage: kriging_closed_loop_export.lua SCENARIOS DIR")
package.path = scenarios .. "/?.lua;" .. package.path
local seed = require "seed"
uq.quiet(true)

local s = seed.scenario(1, 30)

local function write(name, r)
  local points, y = r:points(), r:sample("rmse_x")
  assert(#points == #y and #r:failures() == 0, name .. ": every run done")
  local out = assert(io.open(dir .. "/" .. name, "w"))
  local header = {}
  for j = 1, #points[1] do header[j] = "u" .. j end
  header[#header + 1] = "y"
  out:write(table.concat(header, ","), "\n")
  for i, point in ipairs(points) do
    local row = {}
    for j, v in ipairs(point) do row[j] = string.format("%.17g", v) end
    row[#row + 1] = string.format("%.17g", y[i])
    out:write(table.concat(row, ","), "\n")
  end
  out:close()
end

write("closed_loop_samples.csv", s:montecarlo { samples = 120, design = "lhs", seed = 1,
                                                  outputs = { "rmse_x" } })
local new_runs = os.getenv("MAVUQ_SANITIZED") == "1" and 250 or 1000
write("closed_loop_new.csv", s:montecarlo { samples = new_runs, design = "mc", seed = 2,
                                              outputs = { "rmse_x" } })
