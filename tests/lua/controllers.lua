-- controllers.lua - controllers written in Lua (uq.controller.define): a PD
-- of the thrust vector reproduces the pid plugin with its integral gain 0
-- on the seed's mission in the seed's gust to 1e-9 m (the same thrust
-- vector, clipped to the same limits, through the same attitude loop); a
-- controller of rotor commands holds a hover; an ensemble binds random
-- inputs to its parameters and keeps the samples it fails with their
-- reasons; bad definitions, parameters and results are refused, naming the
-- field or the model.
local check = require "check"
local refused = check.refused
uq.quiet(true)

local seed = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 }, { 2, 2, 1 }, { 1, 2, 1 }, { 1, 1, 1 } }
local pd = uq.controller.define {
  name = "pd", doc = "a PD of the thrust vector", period = 0.01,
  params = { { name = "kp_position", default = { 2, 2, 3 }, unit = "1/s" },
             { name = "kp_velocity", default = { 5, 5, 6 }, unit = "1/s", min = 0 } },
  update = function(t, state, reference, p, vehicle)
    local f = {}
    for a = 1, 3 do
      local e = reference.v[a] + p.kp_position[a] * (reference.r[a] - state.r[a]) - state.v[a]
      f[a] = vehicle.mass * p.kp_velocity[a] * e
    end
    return f[1], f[2], f[3] + vehicle.mass * vehicle.g
  end }

-- the PD against pid { ki_velocity = 0 }, every recorded position and metric
local function fly(controller)
  local run = uq.scenario { plant = uq.plant.quadrotor {}, controller = controller,
                            disturbance = uq.disturbance.sine_gust {}, waypoints = seed,
                            speed = 1, output_rate = 1000 }:run()
  assert(run.status == "completed", run.reason)
  return run
end
local lua_run = fly(pd {})
local c_run = fly(uq.controller.pid { ki_velocity = { 0, 0, 0 } })
local worst = 0
for _, name in ipairs { "rx", "ry", "rz" } do
  local a, b = lua_run:series(name), c_run:series(name)
  assert(#a == #b and #a == 8001, "records of " .. #a .. " and " .. #b .. " samples")
  for i = 1, #a do worst = math.max(worst, math.abs(a[i] - b[i])) end
end
assert(worst < 1e-9, "the Lua PD and pid differ by " .. worst .. " m")
for name, v in pairs(c_run:metrics()) do
  check.near(lua_run:metrics()[name], v, 1e-9 * (1 + math.abs(v)), "metric " .. name)
end
print(string.format("Lua PD against pid with ki = 0: positions within %.2g m", worst))

-- a controller of the rotor commands: the hover speed, from a hover start,
-- holds the vehicle at 1 m
local q = uq.plant.quadrotor { position = { 0, 0, 1 } }
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
local hold = uq.controller.define {
  name = "hold", commands = "rotors", period = 0.005, params = { { name = "w", default = w } },
  update = function(t, state, reference, p) return p.w, p.w, p.w, p.w end }
local run = uq.simulate { plant = q, controller = hold {}, duration = 1 }
assert(math.abs(run:final().rz - 1) < 1e-9, "hover at " .. run:final().rz)

-- an ensemble with random inputs bound to the PD's gains: run (on one
-- thread: Lua's), the samples whose gain is too high failed with the
-- controller's own reason
local picky = uq.controller.define {
  name = "picky", params = { { name = "gain", default = 5 } },
  update = function(t, state, reference, p, vehicle)
    if p.gain > 5.4 then error("gain " .. p.gain .. " too high") end
    local f = {}
    for a = 1, 3 do
      f[a] = vehicle.mass * p.gain * (reference.v[a] + 2 * (reference.r[a] - state.r[a])
                                      - state.v[a])
    end
    return f[1], f[2], f[3] + vehicle.mass * vehicle.g
  end }
local s = uq.scenario { plant = uq.plant.quadrotor {}, waypoints = seed, speed = 1,
                        duration = 1, controller = picky { gain = uq.uniform(4.5, 5.5, "gain") } }
local mc = s:montecarlo { samples = 40, outputs = { "rx" }, threads = 2, seed = 2 }
local failures = mc:failures()
assert(#failures > 0 and mc.done + #failures == 40, #failures .. " failed, " .. mc.done .. " done")
assert(failures[1].reason:find("controller 'picky': picky: update: ", 1, true)
       and failures[1].reason:find("too high", 1, true), failures[1].reason)
for i, p in ipairs(mc:points()) do
  assert(4.5 + 0.5 * (p[1] + 1) <= 5.4, "a done sample of gain above 5.4: sample " .. i)
end

-- bad results fail the run, naming the model and what was expected
local function outcome(update, commands)
  local name = "bad" .. tostring(update):gsub("%W", "")
  local c = uq.controller.define { name = name, commands = commands, update = update }
  local r = uq.scenario { plant = uq.plant.quadrotor {}, controller = c {}, waypoints = seed,
                          speed = 1, duration = 0.1 }:run()
  assert(r.status == "failed", "a bad controller ran to the end")
  return r.reason
end
local why = outcome(function() return 1, 2 end)
assert(why:find("update: expected 3 numbers (fx, fy, fz: the thrust vector in N), got 2 values",
                1, true), why)
why = outcome(function() return 0, 0, 0 / 0 end)
assert(why:find("value 3: expected a finite number, got nan", 1, true), why)
why = outcome(function() return 1, 2, 3 end, "rotors")
assert(why:find("expected 4 numbers (the plant's commands), got 3 values", 1, true), why)
why = outcome(function() error("lost") end)
assert(why:find("update: ", 1, true) and why:find("lost", 1, true), why)

-- bad definitions and parameters, refused naming the field
local def = "uq.controller.define: "
refused({ def .. "option 'commands': expected one of 'thrust', 'rotors', got 'torque'" },
        uq.controller.define, { name = "c1", commands = "torque", update = print })
refused({ def .. "option 'update': expected a function, got nil" },
        uq.controller.define, { name = "c2" })
refused({ def .. "option 'period': expected a number in (0, 10], got -1" }, uq.controller.define,
        { name = "c3", period = -1, update = print })
refused({ def .. "params[1]: option 'default': expected a number or an array of 1 to 16 " ..
          "numbers, got string" },
        uq.controller.define, { name = "c4", params = { { name = "k", default = "x" } },
                                update = print })
refused({ def .. "a controller named 'pd' is already registered" }, uq.controller.define,
        { name = "pd", update = print })
refused({ "pd: kp_position: expected a table of 3 numbers, got number" }, pd, { kp_position = 3 })
refused({ "kp_velocity", "expected" }, pd, { kp_velocity = { -1, 0, 0 } })
local odd = uq.controller.define { name = "odd", commands = "rotors", period = 0.0015,
                                   update = function() return 0, 0, 0, 0 end }
refused({ "period: expected a whole number of integration steps of dt = 0.001 s, got 0.0015 s" },
        uq.simulate, { plant = uq.plant.quadrotor {}, controller = odd {}, duration = 0.1 })

local listed = false
for _, c in ipairs(uq.components()) do
  if c.kind == "controller" and c.name == "pd" then listed = c.origin == "lua:pd" end
end
assert(listed, "uq.components() lists pd, made in Lua")
print("controllers: ok")
