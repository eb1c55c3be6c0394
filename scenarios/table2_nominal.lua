-- table2_nominal.lua - the grid of the seed's Table 2 (v in {0.5, 1, 2} m/s,
-- phi_max in {10, 20, 30} deg) flown deterministically with the gust's germs
-- at their means (xi = 0), our five indexes printed under the seed's.
--
-- The seed's figures are PCE means over the random gust, with an MPC tuning
-- it does not publish; ours are single runs with the documented defaults
-- (DESIGN section 5), so the trends compare, the values need not. With a
-- path argument the table is also written as CSV.
--
--   mavuq scenarios/table2_nominal.lua [csv_path]

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed_paper = require "seed"

local csv = arg and arg[1]
local seed = seed_paper.table2 -- v, phi_max, RMSE(r_x), RMSE(r_y), RMSE(r_z), IADU(phi), IADU(F)
local waypoints = seed_paper.waypoints
local plant = uq.plant.quadrotor { preset = "ardrone2" }
local gust = uq.disturbance.sine_gust {}

local out = csv and assert(io.open(csv, "w"))
if out then
  out:write("v,phi_max,rmse_x,rmse_y,rmse_z,iadu_phi,iadu_thrust,"
            .. "seed_rmse_x,seed_rmse_y,seed_rmse_z,seed_iadu_phi,seed_iadu_thrust\n")
end
print("  v    phi_max        RMSE(r_x)  RMSE(r_y)  RMSE(r_z)  IADU(phi)  IADU(F)")
print("[m/s]  [deg]             [m]        [m]        [m]      [deg]      [N]")
for _, row in ipairs(seed) do
  local v, phi = row[1], row[2]
  local run = uq.scenario { plant = plant, controller = uq.controller.mpc { phi_max = phi },
                            disturbance = gust, waypoints = waypoints, speed = v }:run()
  assert(run.status == "completed", run.reason)
  local m = run:metrics()
  local ours = { m.rmse_x, m.rmse_y, m.rmse_z, m.iadu_phi, m.iadu_thrust }
  print(string.format("%4.1f  %5d   mavuq %10.4f %10.4f %10.4f %10.4f %8.4f", v, phi,
                      table.unpack(ours)))
  print(string.format("             seed  %10.4f %10.4f %10.4f %10.4f %8.4f",
                      table.unpack(row, 3)))
  if out then
    out:write(string.format("%g,%g,%.6g,%.6g,%.6g,%.6g,%.6g,%g,%g,%g,%g,%g\n", v, phi,
                            ours[1], ours[2], ours[3], ours[4], ours[5], table.unpack(row, 3)))
  end
end
if out then
  out:close()
  print("table written to " .. csv)
end
