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
refused({ "scenario:pce", "outputs[1]", "no channel or metric 'rxx'", "did you mean 'rx'" },
        s.pce, s, { order = 1, outputs = { "rxx" } })
refused({ "scenario:pce", "outputs[2]", "no channel or metric 'rmse_xx'",
          "did you mean 'rmse_x'" }, s.pce, s, { order = 1, outputs = { "rx", "rmse_xx" } })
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
refused({ "uq.montecarlo", "f failed at the nominal point", "boom" }, uq.montecarlo,
        function() error("boom") end,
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

-- names users give follow one rule (1 to 63 bytes of UTF-8, no control
-- characters), wherever a name becomes an input's, a parameter's or an output's
refused({ "uq.normal: name:", "without control characters", "got U+000A at byte 3" },
        uq.normal, 0, 1, "ab\ncd")
refused({ "uq.beta: name:", "UTF-8", "invalid byte 0xff at byte 2" }, uq.beta, 2, 3, "a\xffb")
refused({ "uq.uniform: name:", "1 to 63 bytes", "got 64" }, uq.uniform, 0, 1, ("n"):rep(64))
refused({ "uq.gamma: name:", "without control characters", "got U+007F at byte 1" },
        uq.gamma, 2, 1, "\x7f")
refused({ "uq.empirical: name:", "without control characters", "got U+0009" }, uq.empirical,
        { 1, 2 }, "a\tb")
refused({ "uq.distribution: name:", "UTF-8", "got an invalid byte 0xc0" }, uq.distribution,
        { quantile = function(u) return u end, points = 4, name = "\xc0\x80" })
refused({ "uq.normal: name:", "NUL" }, uq.normal, 0, 1, "a\0b")
assert(uq.normal(0, 1, ("n"):rep(63)).name == ("n"):rep(63), "63 bytes make a name")
assert(uq.normal(0, 1, "vitesse \u{e9}\u{e9}").name == "vitesse \u{e9}\u{e9}", "UTF-8 makes a name")
assert(uq.normal(0, 1).name == "" and uq.normal(0, 1, "").name == "", "an input may stay unnamed")
refused({ "uq.disturbance.define: params[1].name:", "without control characters",
          "got U+000A" }, uq.disturbance.define,
        { name = "bad_param", params = { { name = "k\n", default = 1 } },
          force = function() return { 0, 0, 0 } end })
refused({ "uq.controller.define: params[1].name:", "UTF-8" }, uq.controller.define,
        { name = "bad_param_ctrl", params = { { name = "\xff", default = 1 } },
          update = function() return { 0, 0, 0 } end })
local line = function(p) return { p.a, p.a + p.b } end
refused({ "uq.calibrate: parameters: name:", "NUL" }, uq.calibrate,
        { model = line, parameters = { ["a\0b"] = { 0, 1 } }, targets = { 1, 2 } })
refused({ "uq.calibrate: parameters: name:", "without control characters", "U+000A" },
        uq.calibrate, { model = line, parameters = { ["a\n"] = { 0, 1 } }, targets = { 1, 2 } })

-- uq.calibrate reads every field it is given
refused({ "uq.calibrate: start: no parameter 'c'", "parameters: a, b" }, uq.calibrate,
        { model = line, parameters = { a = { 0, 1 }, b = { 0, 1 } }, start = { c = 0.5 },
          targets = { 1, 2 } })
refused({ "uq.calibrate: weights: expected 2 (one per target), got 3" }, uq.calibrate,
        { model = line, parameters = { a = { 0, 1 }, b = { 0, 1 } }, targets = { 1, 2 },
          weights = { 1, 1, 1 } })
refused({ "uq.calibrate: targets:", "got key [4] after a hole at [3]" }, uq.calibrate,
        { model = line, parameters = { a = { 0, 1 }, b = { 0, 1 } },
          targets = { 1, 2, [4] = 3 } })
refused({ "uq.calibrate: parameters.a:", "got key [4] after a hole at [3]" }, uq.calibrate,
        { model = line, parameters = { a = { 0, 1, [4] = 2 }, b = { 0, 1 } }, targets = { 1, 2 } })
refused({ "uq.calibrate: targets.rx: expected as many values as times t, got 2 times and 1 value" },
        uq.calibrate, { model = s, targets = { rx = { t = { 0.5, 1 }, value = { 0.1 } } } })
refused({ "uq.calibrate: weights.rx: expected 2 (one per value), got 1" }, uq.calibrate,
        { model = s, targets = { rx = { t = { 0.5, 1 }, value = { 0.1, 0.2 } } },
          weights = { rx = { 1 } } })
refused({ "uq.calibrate: parameters: no parameter 'xi9'", "parameters: xi1" }, uq.calibrate,
        { model = s, parameters = { xi9 = { -1, 1 } }, targets = { rx = { t = { 1 }, value = { 0 } } } })
local fitted = uq.calibrate { model = line, parameters = { a = { 0, 2 }, b = { 0, 2 } },
                              start = { a = 0.5 }, targets = { 1, 2 } }
check.near(fitted.parameters.a, 1, 1e-6, "a calibration with a start by name")
local long = ("\u{e9}"):rep(31) .. "a" -- 63 bytes, whole in the report
local lf = uq.calibrate { model = function(p) return p[long] end, parameters = { [long] = { 0, 2 } },
                          targets = 1 }
assert(lf.report:find("\n  " .. long .. " = ", 1, true), "a long name cut in the report: " .. lf.report)

-- uq.fit reads every value of a row: none longer than the inputs, no unknown key
local u, v = uq.uniform(0, 1, "u"), uq.uniform(0, 1, "v")
refused({ "uq.fit: x[2]: expected a row of 2 values (one per input), got one at [3]" }, uq.fit,
        { inputs = { u, v }, x = { { 0.1, 0.2 }, { 0.3, 0.4, 0.5 }, { 0.5, 0.6 } },
          y = { 1, 2, 3 }, order = 1 })
refused({ "uq.fit: x[1]: expected values by the inputs' names, got 'w', no input's" }, uq.fit,
        { inputs = { u, v }, x = { { u = 0.1, v = 0.2, w = 0.3 }, { 0.3, 0.4 }, { 0.5, 0.6 } },
          y = { 1, 2, 3 }, order = 1 })
refused({ "uq.fit: x:", "got key [5] after a hole at [4]" }, uq.fit,
        { inputs = { u, v }, x = { { 0.1, 0.2 }, { 0.3, 0.4 }, { 0.5, 0.6 }, [5] = { 0.7, 0.8 } },
          y = { 1, 2, 3 }, order = 1 })
refused({ "uq.fit: y:", "got key 'extra'" }, uq.fit,
        { inputs = { u, v }, x = { { 0.1, 0.2 }, { 0.3, 0.4 }, { 0.5, 0.6 } },
          y = { 1, 2, 3, extra = 4 }, order = 1 })
local byname = uq.fit { inputs = { u, v }, y = { 1, 2, 3, 4 }, order = 1,
                        x = { { u = 0.1, v = 0.2 }, { 0.3, 0.8 }, { 0.9, v = 0.4 }, { v = 0.7, u = 0.6 } } }
assert(byname.done == 4, "rows by place and by name are read")

-- one sample of order 0: the expansion interpolates it, and its leave-one-out
-- error is undefined, NaN as the warning says, even for an output that does not vary
local one = uq.fit { inputs = { u }, x = { { 0.3 } }, y = { 2 }, order = 0 }
assert(one:loo("y") ~= one:loo("y"), "the LOO of one sample: got " .. tostring(one:loo("y")))
assert(not tostring(one):find("error", 1, true), "a summary shows an undefined error: " .. tostring(one))

-- an array is a sequence 1..n: a hole or another key is refused, naming it
refused({ "uq.empirical: values:", "got key [5] after a hole at [3]" }, uq.empirical,
        { 1, 2, [5] = 3 })
refused({ "uq.empirical: values:", "got key 'x'" }, uq.empirical, { 1, 2, x = 3 })
refused({ "uq.empirical: values:", "got key [0]" }, uq.empirical, { [0] = 0, 1, 2 })
refused({ "uq.empirical: values:", "a number key that is no integer" }, uq.empirical,
        { 1, 2, [2.5] = 3 })
refused({ "uq.correlate: R[2]:", "got key [4] after a hole at [3]" }, uq.correlate,
        { uq.normal(0, 1), uq.normal(0, 1) }, { { 1, 0.5 }, { 0.5, 1, [4] = 0 } })
refused({ "uq.montecarlo: inputs:", "got key [3] after a hole" }, uq.montecarlo,
        function(a) return a end, { uq.normal(0, 1), [3] = uq.normal(0, 1) })
refused({ "scenario: waypoints:", "got key [4] after a hole at [3]" }, uq.scenario,
        { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
          waypoints = { { 0, 0, 0 }, { 0, 0, 1 }, [4] = { 1, 1, 1 } }, speed = 1 })
refused({ "waypoints[2]:", "got key 'w'" }, uq.scenario,
        { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
          waypoints = { { 0, 0, 0 }, { 0, 0, 1, w = 2 } }, speed = 1 })
refused({ "sine_gust: amplitude:", "got key [5] after a hole at [3]" },
        uq.disturbance.sine_gust, { amplitude = { 0.1, 0.2, [5] = 0.3 } })

-- what was made before the errors is intact
assert(good.done == 4 and #good:std("rx") == #good:times(), tostring(good))
print("uq_bad_input.lua: all checks passed")
