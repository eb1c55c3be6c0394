-- The quadrotor flown open-loop from Lua: components are listed, models read
-- and write their parameters, runs give their channels back, and the flight
-- matches hover, free fall and a scheduled command switch.

local check = require "check"
local near = check.near

local function near(got, want, tol, what)
  assert(math.abs(got - want) <= tol,
         string.format("%s: got %.17g, want %.17g (tol %g)", what, got, want, tol))
end

-- components
local seen = {}
for _, c in ipairs(uq.components()) do seen[c.kind .. "." .. c.name] = c end
assert(seen["plant.quadrotor"] and seen["controller.openloop"], "built-in components listed")
assert(seen["plant.quadrotor"].origin == "built-in")
assert(require("mavuq") == uq, "require 'mavuq' is the preloaded uq")

-- models read and write their parameters
local q = uq.plant.quadrotor { preset = "ardrone2" }
assert(q.mass == 0.429 and q.inertia[3] == 4.804e-3, "AR Drone 2 preset")
q.mass = 0.5
assert(q.mass == 0.5, "write a parameter")
q.mass = 0.429
assert(tostring(q):find("quadrotor plant {mass = 0.429", 1, true), tostring(q))

-- hover: rotors at sqrt(m g / 4 k_f) keep the vehicle where it is
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
near(w, 361.46, 0.005, "hover speed")
q.rotor_speeds = { w, w, w, w }
q.position = { 1, 1, 1 }
local hold = uq.controller.openloop { speed = { w, w, w, w } }
local run = uq.simulate { plant = q, controller = hold, duration = 3 }
assert(run.status == "completed" and run.reason == "", run.reason)
assert(#run == 301, "3 s at 100 Hz is 301 samples, got " .. #run)
local last = run:final()
near(last.t, 3, 1e-12, "final time")
for _, k in ipairs { "rx", "ry", "rz" } do near(last[k], 1, 1e-9, "hover " .. k) end

-- free fall: r_z = r_z0 - g t^2 / 2 at every recorded sample
local fall = uq.plant.quadrotor { position = { 0, 0, 20 }, rotor_speeds = { 0, 0, 0, 0 } }
local off = uq.controller.openloop {}
run = uq.simulate { plant = fall, controller = off, duration = 1.5, output_rate = 50 }
local t, rz = run:times(), run:series("rz")
assert(#t == 76 and #rz == 76, "1.5 s at 50 Hz")
for i = 1, #t do near(rz[i], 20 - q.g * t[i] ^ 2 / 2, 1e-9, "free fall at t = " .. t[i]) end

-- a schedule switches the command at the step nearest each row's time
local sched = uq.controller.openloop {
  speed = { 0, 0, 0, 0 },
  schedule = { { 0.5, w, w, w, w }, { 1.0, 2 * w, 2 * w, 2 * w, 2 * w } },
}
run = uq.simulate { plant = fall, controller = sched, duration = 1.2, output_rate = 1000 }
local cmd = run:series("omega_cmd3")
for i, ti in ipairs(run:times()) do
  local want = ti < 0.4995 and 0 or ti < 0.9995 and w or 2 * w
  near(cmd[i], want, 0, "command at t = " .. ti)
end
local s = run:sample(1)
assert(s.t == 0 and s.rz == 20 and s.omega1 == 0, "first sample")

print("openloop.lua: all checks passed")
