-- names_messages.lua - the names and messages of the Lua API:
--   * metrics and channels share one namespace: every metric a run has is
--     reachable by name in an ensemble (no channel takes its name), the
--     metric limited_count beside the channel limited_updates;
--   * every method of every userdata type called with a dot (s.pce{...})
--     or without its object (s.run()) says which method, to use a colon,
--     and what it got ("no value" for nothing);
--   * an empty path or plugin name is refused naming the argument;
--   * integer limits print exactly (the seed's 2^53, not 9.0072e+15);
--   * times print in the digits that tell them apart;
--   * a random input of a copula shows it and reads its correlations.
local check = require "check"

-- metrics and channels -------------------------------------------------------

local s = uq.scenario {
  plant = uq.plant.quadrotor {}, controller = uq.controller.mpc { phi_max = 5 },
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05, "ax"), 0.2, 0.2 } },
  waypoints = { { 0, 0, 0 }, { 1, 0, 1 } }, speed = 1 }
local run = s:run()
local channels = {}
for _, c in ipairs(run:channels()) do channels[c] = true end
local metrics = run:metrics()
local nmetrics = 0
for name in pairs(metrics) do
  nmetrics = nmetrics + 1
  assert(not channels[name], "metric " .. name .. " is also a channel")
end
assert(nmetrics == 8, "the mpc run with a mission has every metric: " .. nmetrics)
assert(channels.limited_updates and metrics.limited_count, "limited_updates and limited_count")
-- the tilt limit of 5 degrees binds on this climb: the count is no zero
assert(metrics.limited_count > 0, "no update was limited")
-- the count covers the updates before the end: the channel's value at the
-- last output time before it, at most the one update at t = duration more
local lu = run:series("limited_updates")
assert(metrics.limited_count >= lu[#lu - 1] and metrics.limited_count <= lu[#lu],
       string.format("limited_count %g beside the channel's %g, %g", metrics.limited_count,
                     lu[#lu - 1], lu[#lu]))

-- each name reaches its own output: the channel a series, the metric a scalar
local mc = s:montecarlo { samples = 3, seed = 1, outputs = { "limited_updates", "limited_count" } }
local outs = mc:outputs()
assert(#outs == 2 and outs[1] == "limited_updates" and outs[2] == "limited_count",
       table.concat(outs, " "))
assert(#mc:metrics() == 1 and mc:metrics()[1] == "limited_count", "the metric is a scalar")
assert(type(mc:mean("limited_count")) == "number", "the metric's mean")
check.refused({ "'limited_updates' is a series" }, mc.probability, mc, "limited_updates", ">", 1)

-- the dot and the missing object -------------------------------------------

-- Every method of the type of obj (its metatable's methods table), called
-- with a dot on a table and with nothing: each message names type:method,
-- says to call it with a colon, and what it got.
local function check_methods(obj, what, least)
  local index = getmetatable(obj).__index
  local _, methods = debug.getupvalue(index, 1)
  assert(type(methods) == "table", what .. ": no methods table")
  local n = 0
  for name, f in pairs(methods) do
    n = n + 1
    assert(obj[name] == f, what .. "." .. name .. " is not its method")
    local call = what .. ":" .. name .. ": expected a " .. what .. " as argument 1 (call its " ..
                 "methods with a colon, x:" .. name .. "(...)), got "
    check.refused({ call .. "table" }, f, { order = 2 })
    check.refused({ call .. "no value" }, f)
    check.refused({ call .. "string" }, f, "rx")
  end
  assert(n >= least, string.format("%s: %d methods, expected at least %d", what, n, least))
end
check_methods(s, "scenario", 6)  -- run, inputs, pce, surrogate, montecarlo, sobol
check_methods(run, "run", 7)     -- times, series, sample, final, channels, metrics, write_csv
check_methods(mc, "result", 25)
-- a result loaded from a study file is the same type, with the same methods
mc:save("names.h5")
check_methods(uq.load("names.h5"), "result", 25)
os.remove("names.h5")
-- a random input and a model have fields, no methods: a dot call of a
-- field is a call of a number
assert(type(uq.normal(0, 1).mean) == "number" and type(uq.plant.quadrotor {}.mass) == "number")

-- empty paths and names -----------------------------------------------------

check.refused({ "uq.load_plugin: path_or_name: expected the path of a shared object (with a '/') " ..
                "or a plugin's name (looked for as <name>.so in the plugin directories), got an " ..
                "empty string" }, uq.load_plugin, "")
check.refused({ "no plugin 'gust.so.so'", "a name comes without .so" }, uq.load_plugin, "gust.so")
check.refused({ "run:write_csv: path: expected a file's path, got an empty string" },
              run.write_csv, run, "")
check.refused({ "write_csv: path: expected a file's path, got an empty string" }, mc.write_csv, mc, "")
check.refused({ "save: path: expected a file's path, got an empty string" }, mc.save, mc, "")
check.refused({ "uq.load: path: expected a file's path, got an empty string" }, uq.load, "")
check.refused({ "uq.empirical: file: expected a file's path, got an empty string" }, uq.empirical,
              { file = "", column = "x" })
check.refused({ "checkpoint: expected a file's path, got an empty string" }, s.montecarlo, s,
              { samples = 2, checkpoint = "" })

-- exact limits --------------------------------------------------------------

-- 2^53 is the largest seed: the message gives it in its digits
check.refused({ "seed: expected a whole number in [0, 9007199254740992], got -1" }, s.pce, s,
              { seed = -1 })
check.refused({ "in [0, 9007199254740992]" }, uq.montecarlo, function(x) return x end,
              { uq.normal(0, 1) }, { seed = 2 ^ 53 + 2 })
-- 1e8 samples at most: the limit exact in its shortest form, the value given in its digits
check.refused({ "samples: expected a whole number in [2, 1e+08], got 100000001" },
              s.montecarlo, s, { samples = 100000001 })

-- times that stay distinct --------------------------------------------------

-- a floor above the start fails the first step: the run recorded t = 0 alone
local low = uq.simulate { plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
                          duration = 1, floor = 1e6 }
assert(tostring(low):find("t = 0 .. 0 s; below the floor", 1, true), tostring(low))
assert(low.reason:find("at t = 0.001 s$"), low.reason)
-- a free fall at 0.1 ms steps through a floor it reaches at t* = 123.4567 s
-- (r_z = -g t^2 / 2, exact for RK4): the first step below it, in 7 digits
local g, tstar = 9.80665, 123.4567
local fall = uq.simulate { plant = uq.plant.quadrotor { rotor_speeds = { 0, 0, 0, 0 } },
                           controller = uq.controller.openloop {}, dt = 1e-4, output_rate = 1,
                           duration = 200, floor = -g * tstar ^ 2 / 2 }
local at = fall.reason:match("at t = (%S+) s$")
assert(at and #at:gsub("%D", "") >= 7 and math.abs(tonumber(at) - tstar) <= 1e-4, fall.reason)
assert(tostring(fall):find("t = 0 .. 123 s;", 1, true), tostring(fall))
-- and the position just below the floor and the floor, in digits that differ
local z, floor = fall.reason:match("r_z = (%S+) m < floor = (%S+) m")
assert(z and z ~= floor and tonumber(z) < tonumber(floor), fall.reason)
-- 1000 s and one step more: its last time is no 1000 (as %g would have it)
local q = uq.plant.quadrotor {}
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
q.rotor_speeds = { w, w, w, w }
local f = uq.simulate { plant = q, controller = uq.controller.openloop { speed = { w, w, w, w } },
                        output_rate = 1, duration = 1000.001 }
assert(tostring(f):find("t = 0 .. 1000.001 s", 1, true), tostring(f))

-- copulas -------------------------------------------------------------------

local ka, kb, kc = uq.correlate({ uq.normal(2, 0.5, "ka"), uq.normal(1, 0.2), uq.uniform(0, 1, "kc") },
                                { { 1, 0.5, -0.25 }, { 0.5, 1, 0.125 }, { -0.25, 0.125, 1 } })
assert(tostring(ka) == "normal(2, 0.5) 'ka' (in a Gaussian copula of 3 inputs: .correlation)",
       tostring(ka))
assert(tostring(uq.normal(0, 1)) == "normal(0, 1)", "no copula, no mention")
-- by name, an unnamed one by its place in the list
assert(ka.correlation[2] == 0.5 and ka.correlation.kc == -0.25, "ka's correlations")
assert(kb.correlation.ka == 0.5 and kb.correlation.kc == 0.125, "kb's correlations")
local n = 0
for _ in pairs(kc.correlation) do n = n + 1 end
assert(n == 2 and kc.correlation.ka == -0.25 and kc.correlation[2] == 0.125, "kc's two others")
-- an affine function of an input: its input's correlations, negated when its scale is
assert((2 * ka + 1).correlation.kc == -0.25 and (-ka).correlation.kc == 0.25, "derived inputs")
assert(uq.normal(0, 1).correlation == nil, "no copula: nil")
assert(tostring(3 * ka):find("in a Gaussian copula of 3 inputs", 1, true), tostring(3 * ka))

print("names and messages: all checks passed")
