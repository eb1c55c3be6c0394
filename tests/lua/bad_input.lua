-- Bad input from Lua: each mistake is a Lua error that names the field, what
-- was expected and what was given; nothing made before it is lost.

local q = uq.plant.quadrotor {}
local c = uq.controller.openloop {}
local good = uq.simulate { plant = q, controller = c, duration = 0.1 }

local function refused(want, f, ...)
  local ok, msg = pcall(f, ...)
  assert(not ok, "accepted, wanted an error with: " .. table.concat(want, " | "))
  for _, w in ipairs(want) do
    assert(msg:find(w, 1, true), string.format("message %q lacks %q", msg, w))
  end
end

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

-- what was made before the errors is intact
assert(#good == 11 and good.status == "completed", tostring(good))
assert(q.mass == 0.429)
print("bad_input.lua: all checks passed")
