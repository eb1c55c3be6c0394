-- Bad input from Lua: each mistake is a Lua error that names the field, what
-- was expected and what was given; nothing made before it is lost.

local check = require "check"
local refused = check.refused

local q = uq.plant.quadrotor {}
local c = uq.controller.openloop {}
local good = uq.simulate { plant = q, controller = c, duration = 0.1 }

local quad, sim = uq.plant.quadrotor, uq.simulate
refused({ "quadrotor", "no parameter 'mas'", "did you mean 'mass'" }, quad, { mas = 1 })
refused({ "quadrotor", "mass", "expected a number", "got string" }, quad, { mass = "1" })
refused({ "quadrotor", "mass", "(0, 10000] kg", "got 0" }, quad, { mass = 0 })
refused({ "quadrotor", "mass", "got -2" }, quad, { mass = -2 })
refused({ "quadrotor", "mass", "got nan" }, quad, { mass = 0 / 0 })
refused({ "quadrotor", "k_f", "got inf" }, quad, { k_f = math.huge })
refused({ "quadrotor", "inertia", "3 numbers", "got 2" }, quad, { inertia = { 1, 2 } })
refused({ "quadrotor", "inertia[2]", "expected a number", "got string" }, quad,
        { inertia = { 1, "x", 3 } })
refused({ "quadrotor", "inertia", "expected a table", "got number" }, quad, { inertia = 1 })
refused({ "quadrotor", "preset", "did you mean 'ardrone2'" }, quad, { preset = "ardrone" })
refused({ "quadrotor", "named by strings" }, quad, { 1, 2 })
refused({ "openloop", "schedule[2]", "5 numbers", "got 4" }, uq.controller.openloop,
        { schedule = { { 0, 1, 1, 1, 1 }, { 1, 1, 1, 1 } } })
refused({ "openloop", "speed[1]", "got -1" }, uq.controller.openloop,
        { speed = { -1, 0, 0, 0 } })
refused({ "quadrotor", "mass" }, function() q.mass = -1 end)
assert(q.mass == 0.429, "a refused write left the model as it was")

refused({ "simulate", "duration", "required" }, sim, { plant = q, controller = c })
refused({ "simulate", "dt", "(0, 1] s", "got 0" }, sim,
        { plant = q, controller = c, duration = 1, dt = 0 })
refused({ "simulate", "dt", "got -0.001" }, sim,
        { plant = q, controller = c, duration = 1, dt = -0.001 })
refused({ "simulate", "duration", "got 0" }, sim, { plant = q, controller = c, duration = 0 })
refused({ "simulate", "duration", "got -5" }, sim, { plant = q, controller = c, duration = -5 })
refused({ "simulate", "duration", "1e+06", "got 1e+300" }, sim,
        { plant = q, controller = c, duration = 1e300 })
refused({ "simulate", "duration", "got nan" }, sim,
        { plant = q, controller = c, duration = 0 / 0 })
refused({ "simulate", "GiB", "limit" }, sim,
        { plant = q, controller = c, duration = 9e5, output_rate = 1000 })
refused({ "simulate", "output_rate", "whole number" }, sim,
        { plant = q, controller = c, duration = 1, output_rate = 300 })
refused({ "simulate", "no parameter 'durtion'", "did you mean 'duration'" }, sim,
        { plant = q, controller = c, durtion = 1 })
refused({ "simulate", "controller", "expected a controller model", "got plant" }, sim,
        { plant = q, controller = q, duration = 1 })
refused({ "simulate", "plant", "got nil" }, sim, { controller = c, duration = 1 })
refused({ "quadrotor", "attitude[2]", "(-90, 90)", "got 90" }, sim,
        { plant = quad { attitude = { 0, 90, 0 } }, controller = c, duration = 1 })
refused({ "run:series", "no channel 'rzz'", "did you mean 'rz'" }, good.series, good, "rzz")
refused({ "run:sample", "[1, 11]", "got 12" }, good.sample, good, 12)

-- the closed loop: controllers, missions, scenarios
local mpc, pid, scen = uq.controller.mpc, uq.controller.pid, uq.scenario
local seed = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 } }
local function fly(ctrl, extra)
  local t = { plant = q, controller = ctrl, waypoints = seed, speed = 1 }
  for k, v in pairs(extra or {}) do t[k] = v end
  return scen(t):run()
end
refused({ "mpc", "phi_max", "(0, 90) deg", "got 0" }, mpc, { phi_max = 0 })
refused({ "mpc", "phi_max", "got 90" }, mpc, { phi_max = 90 })
refused({ "pid", "phi_max", "got -5" }, pid, { phi_max = -5 })
refused({ "mpc", "horizon", "[1, 200]", "got 0" }, mpc, { horizon = 0 })
refused({ "mpc", "horizon", "whole number", "got 2.5" }, mpc, { horizon = 2.5 })
refused({ "mpc", "q_position[1]", "got 0" }, mpc, { q_position = { 0, 10, 10 } })
refused({ "mpc", "q_velocity[3]", "got -1" }, mpc, { q_velocity = { 1, 1, -1 } })
refused({ "mpc", "r_thrust[2]", "got 0" }, mpc, { r_thrust = { 2, 0, 2 } })
refused({ "scenario:run", "mpc", "period", "whole number of integration steps", "0.0525" },
        fly, mpc { period = 0.0525 })
refused({ "scenario:run", "pid", "period", "0.0015" }, fly, pid { period = 0.0015 })
refused({ "scenario:run", "mpc", "f_min_ratio", "below f_max" }, fly,
        mpc { f_max_ratio = 0.1, f_min_ratio = 0.99 })
refused({ "scenario:run", "mpc", "hover thrust" }, fly, mpc { f_max_ratio = 0.1 })
refused({ "scenario:run", "pid", "hover thrust" }, fly, pid { f_max_ratio = 0.1 })
refused({ "simulate", "mpc", "expected a mission" }, sim,
        { plant = q, controller = mpc {}, duration = 1 })
refused({ "scenario", "waypoints", "at least two points", "got 1" }, scen,
        { plant = q, controller = mpc {}, waypoints = { { 1, 1, 0 } }, speed = 1 })
refused({ "scenario", "waypoints[2][2]", "expected a number", "got string" }, scen,
        { plant = q, controller = mpc {}, waypoints = { { 1, 1, 0 }, { 1, "a", 1 } }, speed = 1 })
refused({ "scenario", "waypoints[2]", "expected a point" }, scen,
        { plant = q, controller = mpc {}, waypoints = { { 1, 1, 0 }, { 1, 1 } }, speed = 1 })
refused({ "scenario", "waypoints", "expected a table of points", "got number" }, scen,
        { plant = q, controller = mpc {}, waypoints = 3, speed = 1 })
refused({ "scenario", "speed", "> 0 m/s", "got 0" }, scen,
        { plant = q, controller = mpc {}, waypoints = seed, speed = 0 })
refused({ "scenario", "speed", "got -1" }, scen,
        { plant = q, controller = mpc {}, waypoints = seed, speed = -1 })
refused({ "scenario", "speed", "got nil" }, scen,
        { plant = q, controller = mpc {}, waypoints = seed })
refused({ "scenario", "speed", "without waypoints" }, scen,
        { plant = q, controller = mpc {}, speed = 1, duration = 1 })
refused({ "scenario", "disturbance", "expected a disturbance model", "got controller" }, scen,
        { plant = q, controller = c, disturbance = c, duration = 1 })
refused({ "sine_gust", "amplitude", "3 numbers", "got 6" }, uq.disturbance.sine_gust,
        { amplitude = { 0.2, 0.2, 0.2, 0.1, 0.1, 0.1 } })
refused({ "sine_gust", "frequency[2]", "expected a number in [0, 10000] rad/s", "got -1" },
        uq.disturbance.sine_gust, { frequency = { 1, -1, 1 } })
refused({ "sine_gust", "no parameter 'xi'" }, uq.disturbance.sine_gust, { xi = { 0, 0, 0 } })
-- plant variants and aerodynamics, wind models: names, signs, times
refused({ "quadrotor", "rotors", "'first_order', 'ideal'", "did you mean 'ideal'" },
        uq.plant.quadrotor, { rotors = "idael" })
refused({ "quadrotor", "gyroscopic", "'on', 'off'", "got 'of'" }, uq.plant.quadrotor,
        { gyroscopic = "of" })
refused({ "quadrotor", "rotor_drag", "expected a number in [0, 100]", "got -0.1" },
        uq.plant.quadrotor, { rotor_drag = -0.1 })
refused({ "quadrotor", "body_drag", "got -1" }, uq.plant.quadrotor, { body_drag = -1 })
refused({ "quadrotor", "preset", "ardrone2_aero" }, uq.plant.quadrotor, { preset = "ardrone2_areo" })
refused({ "sine_gust", "acts_on", "'force', 'torque'" }, uq.disturbance.sine_gust,
        { acts_on = "moment" })
refused({ "one_cosine", "amplitude", "got -2" }, uq.disturbance.one_cosine, { amplitude = -2 })
refused({ "one_cosine", "duration", "got 0" }, uq.disturbance.one_cosine, { duration = 0 })
refused({ "one_cosine", "shape", "did you mean 'ramp'" }, uq.disturbance.one_cosine,
        { shape = "rmap" })
refused({ "dryden", "sigma[3]", "got -0.5" }, uq.disturbance.dryden, { sigma = { 1, 1, -0.5 } })
refused({ "dryden", "length[1]", "got 0" }, uq.disturbance.dryden, { length = { 0, 10, 10 } })
local short = uq.disturbance.dryden { xi = { 0.5, -1 } } -- leading germs; the rest keep 0
assert(#short.xi == 96 and short.xi[1] == 0.5 and short.xi[2] == -1 and short.xi[3] == 0,
       "a shorter xi sets the leading germs")
local long = {}
for k = 1, 97 do long[k] = 0 end
refused({ "dryden", "xi", "at most 96 numbers", "got 97" }, uq.disturbance.dryden, { xi = long })
refused({ "dryden", "xi[4]", "without a gap", "element 4 after 0" }, uq.disturbance.dryden,
        { xi = { [4] = uq.normal(0, 1) } })
refused({ "dryden", "xi[5]", "element 5 after 3" }, uq.disturbance.dryden, { xi = { 0, 0, 0, [5] = 1 } })
-- a tiny direction is still a direction
local tiny = uq.simulate { plant = q, controller = mpc {}, waypoints = seed, speed = 1,
  disturbance = uq.disturbance.one_cosine { direction = { 1e-300, 0, 0 } } }
assert(tiny.status == "completed" and tiny:final().wind_x == 0, tiny.reason)
refused({ "dryden", "realisation", "'sines', 'noise'" }, uq.disturbance.dryden,
        { realisation = "white" })
local late = uq.scenario { plant = q, controller = mpc {}, waypoints = seed, speed = 1,
                           disturbance = uq.disturbance.one_cosine { start = 100 } }
refused({ "one_cosine", "start", "before the end of the run", "got 100 s" }, late.run, late)
local late_wind = uq.scenario { plant = q, controller = mpc {}, waypoints = seed, speed = 1,
                                disturbance = { uq.disturbance.sine_gust {},
                                                uq.disturbance.wind { start = 1e3 } } }
refused({ "wind", "start", "got 1000 s" }, late_wind.run, late_wind)
local unused = os.tmpname()
refused({ "run:write_csv", "columns[2]", "no channel 'rzz'", "did you mean 'rz'" },
        good.write_csv, good, unused, { "rx", "rzz" })
os.remove(unused)
refused({ "run:write_csv", "path", "cannot write" }, good.write_csv, good,
        "/nonexistent/dir/x.csv")

-- unknown names in the constructor tables and scenarios
refused({ "uq.plant", "no plant named 'quadrotr'", "did you mean 'quadrotor'" },
        function() return uq.plant.quadrotr end)
refused({ "scenario", "duration", "required", "or give waypoints and speed" }, uq.scenario,
        { plant = q, controller = c })
local sc = uq.scenario { plant = q, controller = c, duration = 1 }
refused({ "bad_input.lua:", "scenario: no field 'durration'", "did you mean 'duration'" },
        function() return sc.durration end)
assert(sc.duration == 1 and sc.waypoints == nil, "scenario fields")

-- the setting the user gave is blamed: a tiny speed, not the duration it implies
check.refused({ "scenario: speed: expected at least", "got 1e-09 m/s" }, uq.scenario,
              { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
                waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1e-9 })

-- the value is echoed as given, not rounded to the limit it exceeds
check.refused({ "quadrotor: mass", "got 100000001" }, uq.plant.quadrotor, { mass = 100000001 })
check.refused({ "run:sample: index", "got 4611686018427387904" }, good.sample, good, 2^62)

-- what was made before the errors is intact
assert(#good == 11 and good.status == "completed", tostring(good))
assert(q.mass == 0.429)
print("bad_input.lua: all checks passed")
