-- lua_threads.lua - models written in Lua on several threads: each worker
-- runs a copy of the model on a Lua state of its own, and the ensemble
-- equals the one-thread run sample for sample, bit for bit (a disturbance
-- whose force reads nested tables, a cycle, a shared upvalue, a global and
-- the math library; controllers of the thrust vector and of the rotors;
-- Lua functions of two inputs and of a series), and its samples in batches
-- equal to their runs alone. What cannot be copied is refused by
-- name: an upvalue keeps the ensemble on one thread with a note on stderr
-- (the answer the same), a global that cannot be copied fails the samples
-- that read it, naming it.
local check = require "check"
uq.quiet(true)

-- Every output of a and b, at every time, equal sample for sample.
local function same_samples(a, b, what)
  assert(a.done == a.samples and b.done == b.samples and a.done > 0, what .. ": all done")
  for _, name in ipairs(a:outputs()) do
    local times = a:times()
    for k = 1, #times > 0 and #times or 1 do
      local t = times[k]
      local x, y = a:sample(name, t), b:sample(name, t)
      assert(#x == #y and #x == a.samples, what .. ": sample count")
      for i = 1, #x do
        assert(x[i] == y[i], string.format("%s: %s at t = %s, sample %d: %.17g ~= %.17g", what,
                                           name, tostring(t), i, x[i], y[i]))
      end
    end
  end
end

-- a disturbance: nested tables (a cycle among them), two closures sharing
-- an upvalue, a global, math, and the run's data
GUST_GAIN = 0.4
local shape = { amplitude = { 1.5, 0.5 }, phase = { 0.2 } }
shape.self = shape
local count = 0
local function bump() count = count + 1 return count end
local function wave(t) return math.sin(shape.self.amplitude[1] * t + shape.phase[1]) end
local gust = uq.disturbance.define {
  name = "threaded_gust", params = { { name = "amp", default = 1, unit = "N" } },
  init = function(p) return { calls = 0, reset = bump } end,
  force = function(t, state, p, data)
    data.calls = data.calls + 1
    local drag = -0.05 * state.v[1] * math.abs(state.v[1])
    return GUST_GAIN * p.amp * wave(t) + drag, shape.amplitude[2] * 0.1 * math.cos(t), 0
  end }
local s = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = gust { amp = uq.normal(1, 0.3, "amp") },
  waypoints = { { 0, 0, 0 }, { 1, 0, 1 } }, speed = 1 }
local one = s:montecarlo { samples = 24, outputs = { "rx", "rz", "vx" }, threads = 1, seed = 5 }
local two = s:montecarlo { samples = 24, outputs = { "rx", "rz", "vx" }, threads = 2, seed = 5 }
same_samples(one, two, "Lua disturbance")
assert(one:std("rx", 2) > 0, "the random input moves the vehicle")

-- in batches: the plant of a scenario with a Lua disturbance steps four
-- samples at a time on a thread, their disturbances one by one on one Lua
-- state; each sample equals its run alone (the input a standard normal,
-- so that the sample's value is its germ point), bit for bit
local function gust_scenario(amp)
  return uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
    disturbance = gust { amp = amp }, waypoints = { { 0, 0, 0 }, { 1, 0, 1 } }, speed = 1 }
end
local batched = gust_scenario(uq.normal(0, 1, "amp")):montecarlo { samples = 6, threads = 1,
  outputs = { "rx", "rz", "vx" }, seed = 5 }
for i, point in ipairs(batched:points()) do
  local alone = gust_scenario(point[1]):run()
  for _, name in ipairs { "rx", "rz", "vx" } do
    local series = alone:series(name)
    for k, t in ipairs(batched:times()) do
      local x = batched:sample(name, t)[i]
      assert(x == series[k], string.format("sample %d in a batch, %s at t = %g: %.17g, alone "
                                           .. "%.17g", i, name, t, x, series[k]))
    end
  end
end

-- controllers: a PD of the thrust vector counting its updates in the
-- run's data, and one of the rotor speeds holding the height
local pd = uq.controller.define {
  name = "threaded_pd", params = { { name = "k", default = { 2, 5 }, unit = "1/s" } },
  init = function(p, vehicle) return { updates = 0 } end,
  update = function(t, state, reference, p, vehicle, data)
    data.updates = data.updates + 1
    local f = {}
    for a = 1, 3 do
      f[a] = vehicle.mass * p.k[2] * (reference.v[a] + p.k[1] * (reference.r[a] - state.r[a])
                                      - state.v[a])
    end
    return f[1], f[2], f[3] + vehicle.mass * vehicle.g
  end }
local c = uq.scenario { plant = uq.plant.quadrotor { mass = uq.uniform(0.45, 0.55, "m") },
  controller = pd {}, waypoints = { { 0, 0, 0 }, { 1, 0, 1 } }, speed = 1 }
same_samples(c:montecarlo { samples = 16, outputs = { "rx", "rz" }, threads = 1, seed = 2 },
             c:montecarlo { samples = 16, outputs = { "rx", "rz" }, threads = 2, seed = 2 },
             "Lua thrust controller")
local hold = uq.controller.define {
  name = "threaded_hold", commands = "rotors", params = { { name = "gain", default = 40 } },
  update = function(t, state, reference, p, vehicle)
    local w = math.sqrt(vehicle.mass * vehicle.g / (4 * vehicle.k_f))
              + p.gain * (1 - state.r[3]) - 20 * state.v[3]
    return w, w, w, w
  end }
local h = uq.scenario { plant = uq.plant.quadrotor { mass = uq.uniform(0.45, 0.55, "m") },
  controller = hold {}, duration = 2 }
same_samples(h:montecarlo { samples = 12, outputs = { "rz" }, threads = 1, seed = 4 },
             h:montecarlo { samples = 12, outputs = { "rz" }, threads = 2, seed = 4 },
             "Lua rotor controller")

-- a Lua function of two inputs, by position and by name
local weights = { 2, { 0.5 } }
local function f(a, b) return weights[1] * a + weights[2][1] * math.exp(b) + a * b end
local inputs = { uq.normal(1, 2, "a"), uq.uniform(0, 1, "b") }
same_samples(uq.montecarlo(f, inputs, { samples = 500, seed = 3, threads = 1 }),
             uq.montecarlo(f, inputs, { samples = 500, seed = 3, threads = 2 }), "Lua function")
local series = function(x) return { x, weights[1] * x * x } end
same_samples(uq.montecarlo(series, { uq.uniform(0, 1) }, { samples = 300, threads = 1 }),
             uq.montecarlo(series, { uq.uniform(0, 1) }, { samples = 300, threads = 2 }),
             "Lua function of a series")

-- a global that cannot be copied: each sample on 2 threads that reads it
-- fails, naming it (one thread runs the original, which reads it)
LOG_FILE = io.stdout
local logged = uq.disturbance.define { name = "reads_global_file",
  force = function(t) if LOG_FILE and t < 0 then LOG_FILE:write("") end return 0, 0, 0 end }
local g = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = logged {}, waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1 }
local failed = g:montecarlo { samples = 4, outputs = { "rz" }, threads = 2 }
assert(#failed:failures() == 4, "every sample reads the global: " .. #failed:failures())
local reason = failed:failures()[1].reason
for _, want in ipairs { "global 'LOG_FILE'", "a file handle cannot be copied to another thread",
                        "reads_global_file" } do
  assert(reason:find(want, 1, true), string.format("%q lacks %q", reason, want))
end
assert(#g:montecarlo({ samples = 4, outputs = { "rz" }, threads = 1 }):failures() == 0,
       "one thread reads the global")

-- a table that cannot be copied, named by two globals (the model reads
-- only the second): refused by the name read, whichever the copy meets
-- first (a first refusal leaves nothing half made for the second to
-- take); and the mavuq module named as a whole, not by whichever of its
-- functions comes first
SETTINGS = { gain = 0, out = io.stdout }
ALIAS = SETTINGS
local function fails_reading(name, force, want)
  local d = uq.disturbance.define { name = name, force = force }
  local r = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
    disturbance = d {}, waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1 }
    :montecarlo { samples = 4, outputs = { "rz" }, threads = 2 }
  assert(#r:failures() == 4, name .. ": every sample fails, " .. #r:failures() .. " did")
  for _, f in ipairs(r:failures()) do
    local found = false
    for _, text in ipairs(want) do found = found or f.reason:find(text, 1, true) ~= nil end
    assert(found, string.format("%s: %q names none of the refusals", name, f.reason))
  end
end
fails_reading("reads_alias", function(t)
                if t < 0 then return SETTINGS.gain, 0, 0 end
                return ALIAS.gain, 0, 0
              end, { "field 'out' of global 'ALIAS': a file handle cannot be copied" })
fails_reading("reads_module", function() return uq.clock() * 0, 0, 0 end,
              { "global 'uq': the mavuq module cannot be copied to another thread" })

-- an upvalue that cannot be copied (a file handle, a coroutine, a table
-- with a metatable, a C function of the mavuq module): the ensemble runs on
-- one thread, a note on stderr naming it, and gives the one-thread answer
local mavuq = assert(arg[-1], "the program's path")
local dir = check.tempdir()
local function child(body)
  local script, err = dir .. "/refused.lua", dir .. "/refused.err"
  local w = assert(io.open(script, "w"))
  w:write("uq.quiet(true)\n", body, [[

local s = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = d { x = uq.normal(0, 1) }, waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1 }
local a = s:montecarlo { samples = 6, outputs = { "rz" }, threads = 1, seed = 9 }
local b = s:montecarlo { samples = 6, outputs = { "rz" }, threads = 2, seed = 9 }
local x, y = a:sample("rz", 1), b:sample("rz", 1)
for i = 1, 6 do assert(x[i] == y[i] and b.done == 6, "the answer of one thread") end
]])
  w:close()
  assert(os.execute(string.format("%q %q 2>%q", mavuq, script, err)), check.read(err))
  return check.read(err)
end
local function noted(body, want)
  local err = child(body)
  for _, text in ipairs(want) do
    assert(err:find(text, 1, true), string.format("stderr %q lacks %q", err, text))
  end
end
local force = [[
  force = function(t, state, p) %s return 0.01 * p.x, 0, 0 end }
]]
local function define(name, prelude, use)
  return prelude .. "\nd = uq.disturbance.define { name = '" .. name .. "', params = { { name = "
         .. "'x', default = 0 } },\n" .. string.format(force, use)
end
noted(define("gust", "local log = io.stderr", "if t < 0 then log:write('') end"),
      { "scenario:montecarlo: note: upvalue 'log' of force of disturbance 'gust': a file "
        .. "handle cannot be copied to another thread; the ensemble runs on one thread" })
noted(define("co", "local co = coroutine.create(print)", "if t < 0 then coroutine.resume(co) end"),
      { "upvalue 'co' of force of disturbance 'co': a coroutine cannot be copied" })
noted(define("meta", "local cfg = { k = setmetatable({}, { __index = function() return 1 end }) }",
             "local k = cfg.k.x"),
      { "field 'k' of upvalue 'cfg' of force of disturbance 'meta': a table with a metatable "
        .. "cannot be copied" })
noted(define("module", "local clock = uq.clock", "local now = t < 0 and clock()"),
      { "upvalue 'clock' of force of disturbance 'module': a C function (other than the "
        .. "standard libraries') cannot be copied" })

-- a function model: the note names f, and only when threads are named
local err = (function()
  local script, errf = dir .. "/f.lua", dir .. "/f.err"
  local w = assert(io.open(script, "w"))
  w:write([[
uq.quiet(true)
local out = io.stderr
local function f(x) if x > 1e9 then out:write("") end return x * x end
local a = uq.montecarlo(f, { uq.uniform(0, 1) }, { samples = 50, threads = 1 })
local b = uq.montecarlo(f, { uq.uniform(0, 1) }, { samples = 50, threads = 2 })
assert(a:mean("y") == b:mean("y"))
]])
  w:close()
  assert(os.execute(string.format("%q %q 2>%q", mavuq, script, errf)), check.read(errf))
  return check.read(errf)
end)()
assert(err:find("uq.montecarlo: note: upvalue 'out' of f: a file handle cannot be copied to "
                .. "another thread; the ensemble runs on one thread", 1, true), err)
assert(select(2, err:gsub("note:", "")) == 1, "the note once, for threads = 2: " .. err)

os.execute("rm -r " .. dir)
print("lua_threads: all checks passed")
