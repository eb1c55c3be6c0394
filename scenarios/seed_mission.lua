-- seed_mission.lua - the seed's mission, deterministic: the AR Drone 2 under
-- the MPC flies (1,1,0) -> (1,1,1) -> (2,1,1) -> (2,2,1) -> (1,2,1) -> (1,1,1)
-- while the gust of Eq. 27 pushes it with every germ at its mean (xi = 0).
-- Prints the metrics; with a path argument, writes the trajectory as CSV.
--
--   mavuq scenarios/seed_mission.lua [speed [phi_max [csv_path]]]

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local speed = tonumber(arg and arg[1]) or 1.0
local phi_max = tonumber(arg and arg[2]) or 30
local csv = arg and arg[3]

local s = uq.scenario {
  plant = uq.plant.quadrotor { preset = "ardrone2" },
  controller = uq.controller.mpc { phi_max = phi_max },
  disturbance = uq.disturbance.sine_gust {}, -- Eq. 27 at its nominal values
  waypoints = seed.waypoints,
  speed = speed,
}
local run = s:run()
print(s)
print(run)

local m = run:metrics()
local rows = {
  { "rmse_x", "m", "RMSE(r_x)" }, { "rmse_y", "m", "RMSE(r_y)" }, { "rmse_z", "m", "RMSE(r_z)" },
  { "iadu_phi", "deg", "IADU(phi_cmd)" }, { "iadu_thrust", "N", "IADU(F_cmd)" },
  { "max_tilt", "deg", "largest tilt" }, { "max_thrust", "N", "largest thrust command" },
  { "limited_count", "", "MPC updates with a constraint active" },
}
for _, r in ipairs(rows) do
  print(string.format("  %-38s %10.4f %s", r[3], m[r[1]], r[2]))
end
if csv then
  run:write_csv(csv, { "rx", "ry", "rz", "ref_x", "ref_y", "ref_z", "thrust_cmd", "phi_cmd",
                       "theta_cmd", "psi_cmd" })
  print("trajectory written to " .. csv)
end
