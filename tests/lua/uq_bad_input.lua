-- Bad input to the uncertainty API: each mistake is an error naming the
-- field, what was expected and what was given, and what existed before it
-- is still usable.

local check = require "check"
local refused = check.refused

refused({ "uq.normal", "sigma", "> 0", "got 0" }, uq.normal, 0, 0)
refused({ "uq.normal", "sigma", "got -1" }, uq.normal, 0, -1)
refused({ "uq.normal", "mu", "expected a number", "got string" }, uq.normal, "a", 1)
refused({ "uq.lognormal", "sigma_log", "got 0" }, uq.lognormal, 0, 0)
refused({ "uq.uniform", "b", "> a", "got 1" }, uq.uniform, 2, 1)
refused({ "uq.uniform", "b", "got 2" }, uq.uniform, 2, 2)
refused({ "uq.normal", "mu", "finite", "got nan" }, uq.normal, 0 / 0, 1)

local seed = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 } }
local function scenario(plant, ctrl, dist)
  return uq.scenario { plant = plant or uq.plant.quadrotor {}, controller = ctrl or uq.controller.mpc {},
                       disturbance = dist, waypoints = seed, speed = 1 }
end
local xi = uq.normal(0, 1, "xi1")
local s = scenario(nil, nil, uq.disturbance.sine_gust { amplitude = { 0.2 + 0.1 * xi, 0.2, 0.2 } })
local good = s:pce { order = 1, samples = 4, outputs = { "rx" } }

local six = scenario(nil, nil, uq.disturbance.sine_gust {
  amplitude = { uq.normal(0.2, 0.1), uq.normal(0.2, 0.1), uq.normal(0.2, 0.1) },
  frequency = { uq.normal(math.pi, 0.3), uq.normal(math.pi, 0.3), uq.normal(math.pi, 0.3) } })
refused({ "scenario:pce", "samples", "at least 84", "got 50" }, six.pce, six,
        { order = 3, samples = 50 })
refused({ "uq.montecarlo", "inputs", "at least one random input", "got none" }, uq.montecarlo,
        function() return 1 end, {})
refused({ "scenario:pce", "order", "[0, 30]", "got -1" }, s.pce, s, { order = -1 })
refused({ "scenario:pce", "order", "got 31" }, s.pce, s, { order = 31 })
refused({ "scenario:pce", "order", "whole number", "got 1.5" }, s.pce, s, { order = 1.5 })
refused({ "scenario:pce", "design", "'mc', 'lhs'", "did you mean 'lhs'" }, s.pce, s,
        { design = "lsh" })
refused({ "scenario:pce", "truncation", "(0, 1]", "got 1.5" }, s.pce, s, { truncation = 1.5 })
refused({ "scenario:pce", "truncation", "got 0" }, s.pce, s, { truncation = 0 })
refused({ "scenario:pce", "no parameter 'ordr'", "did you mean 'order'" }, s.pce, s, { ordr = 2 })
refused({ "scenario:pce", "outputs[1]", "no channel 'rxx'", "did you mean 'rx'" }, s.pce, s,
        { order = 1, outputs = { "rxx" } })
refused({ "scenario:montecarlo", "samples", "got 1" }, s.montecarlo, s, { samples = 1 })
refused({ "scenario:montecarlo", "design", "'mc', 'lhs', 'halton'", "got 'tensor'" },
        s.montecarlo, s, { design = "tensor" })
local plain = scenario()
refused({ "scenario:pce", "no random inputs" }, plain.pce, plain, {})

-- random inputs go only where a real number goes
refused({ "mpc", "horizon", "whole number", "got a random input" }, uq.controller.mpc,
        { horizon = uq.normal(20, 1) })
refused({ "sine_gust", "acts_on", "expected a string", "got a random input" },
        uq.disturbance.sine_gust, { acts_on = uq.normal(0, 1) })
refused({ "openloop", "schedule[1][2]", "got a random input" }, uq.controller.openloop,
        { schedule = { { 0, uq.normal(300, 1), 0, 0, 0 } } })
refused({ "quadrotor", "mass", "(0, 10000] kg", "got 0" }, uq.plant.quadrotor,
        { mass = uq.uniform(-1, 1) }) -- its nominal value is out of range

-- functions
local f = function(x) return x end
refused({ "uq.pce", "inputs[1]", "expected a random input", "got number" }, uq.pce, f, { 1 })
refused({ "uq.pce", "inputs[2]", "listed twice" }, uq.pce, f, { xi, xi })
refused({ "uq.pce", "f", "a number or an array", "got string" }, uq.pce,
        function() return "x" end, { xi })
refused({ "uq.montecarlo", "sample 1", "boom" }, uq.montecarlo, function() error("boom") end,
        { xi }, { samples = 10 })

-- queries
refused({ "mean", "no output 'rxx'", "did you mean 'rx'" }, good.mean, good, "rxx")
refused({ "mean", "t", "expected a time in [0, 5]", "got 100" }, good.mean, good, "rx", 100)
refused({ "quantile", "q", "[0, 1]", "got 2" }, good.quantile, good, "rx", 2, 1)
assert(#good:quantile("rx", 0.5) == #good:times(), "a series without t: the band over time")
refused({ "eval", "x", "1 germ value or the inputs by name", "got a table of 2" }, good.eval,
        good, { 0, 0 })
local mc = s:montecarlo { samples = 4, outputs = { "rx" } }
refused({ "sobol", "Monte Carlo result has no surrogate" }, mc.sobol, mc, "rx")

-- two inputs of one name would merge their Sobol indices: refused, both named
refused({ "uq.pce", "inputs", "distinct names", "'a' for inputs 1 and 2" }, uq.pce,
        function(x, y) return x + y end, { uq.uniform(0, 1, "a"), uq.uniform(0, 1, "a") },
        { order = 1 })
local twice = uq.scenario { plant = uq.plant.quadrotor { mass = uq.normal(0.43, 0.01, "m") },
  controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05, "m"), 0, 0 } },
  waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1 }
refused({ "scenario:montecarlo", "inputs", "'m' for inputs 1 and 2" }, twice.montecarlo, twice,
        { samples = 4 })

-- a method called with a dot names itself and its object, not '?'
refused({ "result:mean: expected a result as argument 1", "x:mean(...)", "got number" },
        good.mean, 5, "rx")
refused({ "scenario:run: expected a scenario as argument 1", "got string" }, s.run, "s")

-- assignments to read-only objects say so
refused({ "result: cannot set 'done'", "read-only" }, function() good.done = 1 end)
refused({ "scenario: cannot set 'plant'", "read-only" }, function() s.plant = 1 end)
refused({ "random input: cannot set 'scale'", "read-only" }, function() xi.scale = 2 end)
refused({ "run: cannot set 'status'", "read-only" }, function() s:run().status = 1 end)

-- arguments beyond those a function takes are refused, not dropped
refused({ "uq.normal", "(2 parameters [, name])", "got 4 arguments" }, uq.normal, 0, 1, "x", {})
refused({ "uq.pce", "(f, inputs [, options])", "got 4 arguments" }, uq.pce,
        function(x) return x end, { uq.normal(0, 1) }, {}, 5)
refused({ "uq.montecarlo", "f: expected a function", "got number" }, uq.montecarlo, 5, {})
refused({ "mean", "(name [, t])", "got 3 arguments" }, good.mean, good, "rx", 1, 2)
refused({ "scenario:montecarlo", "got 2 arguments" }, s.montecarlo, s, { samples = 2 }, 1)
refused({ "refit", "got 2 arguments" }, good.refit, good, {}, 1)
refused({ "enrich", "got 2 arguments" }, good.enrich, good, { samples = 1 }, 1)

-- what was made before the errors is intact
assert(good.done == 4 and #good:std("rx") == #good:times(), tostring(good))
print("uq_bad_input.lua: all checks passed")
