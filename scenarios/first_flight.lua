-- first_flight.lua - the AR Drone 2 (seed Table 1) flown open-loop.
--
-- It hovers at 1 m with every rotor at sqrt(m g / 4 k_f); at t = 1 s all
-- four rotors are commanded `factor` times faster (default 1.05) and it
-- climbs. The altitude is printed beside the prediction for ideal rotors,
-- r_z = 1 + g (factor^2 - 1) (t - 1)^2 / 2; the gap is the rotors' lag.
--
--   mavuq scenarios/first_flight.lua [factor]

local factor = tonumber(arg and arg[1]) or 1.05
local step_time, duration = 1.0, 3.0

local q = uq.plant.quadrotor { preset = "ardrone2", position = { 1, 1, 1 } }
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
q.rotor_speeds = { w, w, w, w }
local fw = factor * w
local ctrl = uq.controller.openloop {
  speed = { w, w, w, w },
  schedule = { { step_time, fw, fw, fw, fw } },
}
local run = uq.simulate { plant = q, controller = ctrl, duration = duration }

print(string.format("AR Drone 2: m = %g kg, k_f = %g N/(rad/s)^2, hover at %.2f rad/s",
                    q.mass, q.k_f, w))
print(string.format("rotor command x%.3f at t = %.1f s; %s", factor, step_time, tostring(run)))
print()
print("   t [s]   r_z [m]   ideal [m]   v_z [m/s]   omega_1 [rad/s]")
local a = q.g * (factor ^ 2 - 1)
for i, t in ipairs(run:times()) do
  if i % 25 == 1 then
    local s = run:sample(i)
    local dt = math.max(0, t - step_time)
    print(string.format("%8.2f %9.4f %11.4f %11.4f %17.2f", t, s.rz, 1 + a * dt ^ 2 / 2, s.vz,
                        s.omega1))
  end
end
