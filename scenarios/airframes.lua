-- airframes.lua - the seed's mission (1 m/s, phi_max = 30 deg, no
-- disturbance: the gust of Eq. 27 is a force in newtons, sized for the AR
-- Drone 2, that would blow the 25 g Crazyflie away) flown by every
-- airframe: the quadrotor in
-- its x and plus layouts and its presets (AR Drone 2, RotorS' hummingbird
-- and pelican, the Crazyflie 2.0), the hexarotor (the Firefly; plus; PPNNPN
-- spins; rotors tilted 20 deg) and the octorotor (x, plus, coaxial X8),
-- under mpc and pid with their defaults but f_max_ratio = 1 (the
-- Crazyflie's rotors give 1.43 times its weight). Prints per airframe its
-- mass, hover speed and, under each controller, the RMSE of r_x, r_y, r_z
-- and the steps at which the allocation saturated. The MPC's default
-- weights were set for the 0.43 kg AR Drone 2: on heavier airframes they
-- price thrust higher and track more loosely.
--
--   mavuq scenarios/airframes.lua [quick]
--
-- "quick" flies the same and checks that every flight completes; ctest
-- runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local airframes = {
  { "quadrotor", {}, "AR Drone 2, x" }, { "quadrotor", { layout = "plus" }, "AR Drone 2, plus" },
  { "quadrotor", { preset = "hummingbird" }, "hummingbird" },
  { "quadrotor", { preset = "pelican" }, "pelican" },
  { "quadrotor", { preset = "crazyflie" }, "crazyflie" },
  { "hexarotor", {}, "firefly" }, { "hexarotor", { layout = "plus" }, "hexarotor plus" },
  { "hexarotor", { spins = "ppnnpn" }, "hexarotor PPNNPN" },
  { "hexarotor", { rotor_tilt = 20 }, "hexarotor tilted 20 deg" },
  { "octorotor", {}, "octorotor x" }, { "octorotor", { layout = "plus" }, "octorotor plus" },
  { "octorotor", { layout = "coaxial_x8" }, "coaxial X8" },
}

print(string.format("%-24s %6s %7s   %-30s %-30s", "airframe", "kg", "w0", "mpc: RMSE x y z [m], sat.",
                    "pid: RMSE x y z [m], sat."))
for _, a in ipairs(airframes) do
  local plant = uq.plant[a[1]](a[2])
  local cells = {}
  for _, ctl in ipairs { "mpc", "pid" } do
    local run = uq.simulate { plant = plant, controller = uq.controller[ctl] { f_max_ratio = 1 },
                              waypoints = seed.waypoints, speed = 1 }
    seed.check(run.status == "completed", a[3] .. " " .. ctl .. ": " .. tostring(run.reason))
    local m, saturated = run:metrics(), 0
    for _, s in ipairs(run:series("allocation_stage")) do saturated = saturated + (s > 0 and 1 or 0) end
    cells[#cells + 1] = string.format("%.3f %.3f %.3f, %4d", m.rmse_x, m.rmse_y, m.rmse_z, saturated)
    if ctl == "mpc" then
      cells.w0 = run:sample(1).omega1
    end
  end
  print(string.format("%-24s %6.3f %7.1f   %-30s %-30s", a[3], plant.mass, cells.w0, cells[1],
                      cells[2]))
end
