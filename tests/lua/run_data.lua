-- run_data.lua - the run's own data of models written in Lua: init
-- (p [, vehicle]) is called once for each run, each sample of an ensemble,
-- and what it returns is handed to every force or update of that run.
--   * A PID written in Lua keeps its integral in the data and flies as the
--     built-in pid does (which holds the same integral in C), run after
--     run and over an ensemble of masses, on a mission where no limit
--     binds (then the built-in's integral is never held);
--   * the data is the run's own: a model that checks its time never goes
--     back (which it would, run after run, in data shared between runs)
--     flies every sample of an ensemble, and the same model keeping the
--     time in an upvalue fails the second run;
--   * init sees the parameters and the vehicle the controller is designed
--     for: in uq.calibrate, each candidate's (design = "candidate") or the
--     scenario's nominal one (design = "nominal"), as mavuq(7) says;
--   * an error in init fails the run, naming the model and init.
local check = require "check"

local inits = 0
local pid = uq.controller.define {
  name = "lua_pid", doc = "a cascaded PID of the thrust vector, its integral the run's own",
  params = { { name = "kp_position", default = { 2, 2, 3 }, unit = "1/s" },
             { name = "kp_velocity", default = { 5, 5, 6 }, unit = "1/s" },
             { name = "ki_velocity", default = { 1, 1, 2 }, unit = "1/s^2" } },
  init = function(p, vehicle)
    inits = inits + 1
    assert(p.period == 0.01 and vehicle.mass > 0, "init's parameters and vehicle")
    return { integral = { 0, 0, 0 } }
  end,
  update = function(t, state, reference, p, vehicle, data)
    local f, e = {}, {}
    for a = 1, 3 do
      e[a] = reference.v[a] + p.kp_position[a] * (reference.r[a] - state.r[a]) - state.v[a]
      f[a] = vehicle.mass * (p.kp_velocity[a] * e[a] + p.ki_velocity[a] * data.integral[a])
      data.integral[a] = data.integral[a] + e[a] * p.period
    end
    return f[1], f[2], f[3] + vehicle.mass * vehicle.g
  end }

local mission = { waypoints = { { 0, 0, 0 }, { 1, 0, 1 } }, speed = 0.5 }
local function scenario(plant, controller)
  return uq.scenario { plant = plant, controller = controller, waypoints = mission.waypoints,
                       speed = mission.speed }
end
local function fly(controller)
  local run = scenario(uq.plant.quadrotor {}, controller):run()
  local limited = run:series("limited_updates")
  assert(limited[#limited] == 0, "a limit binds: the built-in pid holds its integral there")
  return run:final()
end
local builtin = fly(uq.controller.pid {})
for k = 1, 3 do -- run after run: the integral starts at zero each time
  local lua = fly(pid {})
  for _, c in ipairs { "rx", "rz", "vx", "vz" } do
    check.near(lua[c], builtin[c], 1e-12, string.format("run %d: %s", k, c))
  end
end
assert(inits == 3, "init called once per run: " .. inits)

-- an ensemble: each sample its own integral (the mass varies, so do they)
local mass = uq.uniform(0.40, 0.46, "mass")
inits = 0
local lua = scenario(uq.plant.quadrotor { mass = mass }, pid {}):montecarlo {
  samples = 6, seed = 3, outputs = { "rx", "rz" } }
assert(inits == 7, "init per sample and for the nominal run: " .. inits)
local ref = scenario(uq.plant.quadrotor { mass = mass }, uq.controller.pid {}):montecarlo {
  samples = 6, seed = 3, outputs = { "rx", "rz" } }
for _, t in ipairs { 1, 2.5, 4 } do
  local a, b = lua:sample("rz", t), ref:sample("rz", t)
  for i = 1, 6 do check.near(a[i], b[i], 1e-12, string.format("sample %d, rz at %g s", i, t)) end
end

-- data shared between runs goes back in time; the run's own never does
local function monotonic(name, shared)
  local last = {}
  return uq.disturbance.define {
    name = name, doc = "no force; it checks that its time never goes back",
    init = not shared and function(p) return {} end or nil,
    force = function(t, state, p, data)
      data = data or last
      assert(not data.t or t >= data.t, "time went back from " .. tostring(data.t) .. " to " .. t)
      data.t = t
      return 0, 0, 0
    end }
end
local own, shared = monotonic("own_time"), monotonic("shared_time", true)
local function ensemble(d)
  return uq.scenario { plant = uq.plant.quadrotor { mass = mass },
                       controller = uq.controller.pid {}, disturbance = d {},
                       waypoints = mission.waypoints, speed = mission.speed }:montecarlo {
    samples = 4, seed = 1, outputs = { "rz" } }
end
assert(ensemble(own).done == 4, "every sample with data of its own completes")
-- (the nominal run flies first, so every sample after it sees its time)
local bad = ensemble(shared)
local why = bad.done == 0 and bad:failures()[1].reason or ""
assert(why:find("shared_time: force: ", 1, true) and why:find("time went back", 1, true),
       "the runs after the first of data shared between them: " .. why)

-- the vehicle init is handed: each candidate's in uq.calibrate, or the
-- scenario's nominal one (the fit itself, of a hover that does not depend
-- on the mass it is designed for, says so in its cautions)
local masses = {}
local probe = uq.controller.define {
  name = "probe", doc = "a hover that records the mass it is designed for",
  init = function(p, vehicle) masses[#masses + 1] = vehicle.mass end,
  update = function(t, state, reference, p, vehicle, data)
    assert(data == nil, "init returned nothing: data is nil")
    return 0, 0, vehicle.mass * vehicle.g
  end }
local drone = uq.scenario { plant = uq.plant.quadrotor { mass = uq.uniform(0.3, 0.6, "m") },
                            controller = probe {}, waypoints = { { 0, 0, 0 }, { 0, 0, 0.1 } },
                            speed = 1, duration = 0.05 }
local function designed_on(design)
  masses = {}
  uq.calibrate { model = drone, targets = { rmse_z = 0, max_tilt = 0 }, design = design,
                 max_evaluations = 4,
                 threads = 1 }
  local lo, hi = math.huge, -math.huge
  for _, m in ipairs(masses) do lo, hi = math.min(lo, m), math.max(hi, m) end
  return lo, hi, #masses
end
local lo, hi, n = designed_on("candidate")
assert(n >= 3 and hi > lo, string.format("each candidate's mass: %d runs, %g .. %g", n, lo, hi))
lo, hi, n = designed_on("nominal")
assert(n >= 3 and math.abs(lo - 0.45) < 1e-15 and hi == lo,
       string.format("the nominal mass, the box's centre: %d runs, %g .. %g", n, lo, hi))

-- an error in init fails the run, naming the model and init
local broken = uq.controller.define {
  name = "broken_init", commands = "rotors", init = function() error("no memory for it") end,
  update = function() return 0, 0, 0, 0 end }
check.refused({ "broken_init: broken_init: init: ", "no memory for it" }, uq.simulate,
              { plant = uq.plant.quadrotor {}, controller = broken {}, duration = 1 })

print("the run's own data of models written in Lua: all checks passed")
