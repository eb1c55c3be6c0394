-- aero.lua - hovering in a constant wind with rotor drag and body drag: at
-- steady state the thrust vector balances weight and drag, so the tilt and
-- its direction follow from the force balance solved here, independently
-- of the controller that holds the vehicle still.
local check = require "check"

local m, g, c, cb = 0.429, 9.80665, 0.05, 0.03
local wind = { 3, -2, 0 }

-- The thrust vector f with f + rotor drag(f) + body drag - m g e3 = 0 for a
-- vehicle at rest (airspeed -wind), by fixed-point iteration.
local function balance()
  local va = { -wind[1], -wind[2], -wind[3] }
  local speed = math.sqrt(va[1] ^ 2 + va[2] ^ 2 + va[3] ^ 2)
  local f = { 0, 0, m * g }
  for _ = 1, 200 do
    local T = math.sqrt(f[1] ^ 2 + f[2] ^ 2 + f[3] ^ 2)
    local n = { f[1] / T, f[2] / T, f[3] / T }
    local dot = n[1] * va[1] + n[2] * va[2] + n[3] * va[3]
    local nf = {}
    for i = 1, 3 do
      local rotor = -c * T * (va[i] - dot * n[i])
      local body = -cb * speed * va[i]
      nf[i] = (i == 3 and m * g or 0) - rotor - body
    end
    f = nf
  end
  local T = math.sqrt(f[1] ^ 2 + f[2] ^ 2 + f[3] ^ 2)
  return { f[1] / T, f[2] / T, f[3] / T }
end

for _, h in ipairs { 0, 0.05 } do
  local s = uq.scenario {
    plant = uq.plant.quadrotor { rotor_drag = c, body_drag = cb, flapping_height = h },
    controller = uq.controller.pid {},
    disturbance = uq.disturbance.wind { velocity = wind },
    waypoints = { { 0, 0, 1 }, { 0, 0, 1.5 } }, speed = 0.5, duration = 40,
  }
  local run = s:run()
  assert(run.status == "completed", run.reason)
  local last = run:final()
  local phi, theta = last.phi, last.theta
  local n = { math.sin(theta), -math.sin(phi) * math.cos(theta), math.cos(phi) * math.cos(theta) }
  local want = balance()
  for i = 1, 3 do
    check.near(last[({ "vx", "vy", "vz" })[i]], 0, 1e-4, "steady velocity " .. i)
    check.near(n[i], want[i], 1e-4, string.format("thrust axis n[%d] (h = %g)", i, h))
  end
  local tilt = math.deg(math.acos(want[3]))
  print(string.format("h = %.2f m: steady tilt %.4f deg, force balance %.4f deg", h,
                      math.deg(math.acos(n[3])), tilt))
  assert(tilt > 1, "the wind should tilt the vehicle by more than a degree")
end

-- Without aerodynamic terms the same wind has no effect: the vehicle stays level.
local still = uq.simulate {
  plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = uq.disturbance.wind { velocity = wind },
  waypoints = { { 0, 0, 1 }, { 0, 0, 1.5 } }, speed = 0.5, duration = 10,
}
check.near(still:final().theta, 0, 1e-9, "theta without drag")
print("aero: ok")
