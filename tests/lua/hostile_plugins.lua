-- hostile_plugins.lua - plugins that misbehave are refused or contained,
-- each with a message that names the component and what it did: an entry
-- that is data, a name of the API, NaN and infinite outputs, a huge force,
-- failures without a message or with one that is not terminated, a
-- thrust controller's preset value without its numbers, and a surrogate
-- method whose every kind of answer is wrong in turn (wild_fit's modes):
-- NaN values at the origin or away from it, NaN or negative moments, Sobol
-- indices of 5, -1, NaN or a first order above the total, an expansion of
-- 10^6 terms from a one-term array (after a fit or a load), without its
-- degrees or coefficients, with a negative degree or a NaN coefficient,
-- a negative validation error, a plan beyond an ensemble's caps, a save
-- beyond its buffer or of no bytes. Each is refused by the fit, the
-- load or the query (a plot too, which gives its files up), naming wild_fit
-- and what it gave; answers within rounding of their range are clipped
-- into it. What was made before still works.
local check = require "check"
local refused = check.refused
local dir = assert(os.getenv("MAVUQ_TEST_PLUGINS"), "MAVUQ_TEST_PLUGINS names the plugins")
local function plugin(name) return dir .. "/libtest_plugin_" .. name .. ".so" end

local before = uq.simulate { plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
                             duration = 0.1 }

-- refused at load
refused({ "uq.load_plugin", "mavuq_plugin", "not a function" }, uq.load_plugin,
        plugin("entry_data"))
refused({ "uq.load_plugin", "'define'", "reserved" }, uq.load_plugin, plugin("shadow"))
-- a surrogate option named as a fit's own key never reaches the method:
-- refused at load, naming the clash, and not registered (loading it again
-- says the same, not "already registered")
for _ = 1, 2 do
  refused({ "uq.load_plugin", "component 'clash': parameter name 'checkpoint' is reserved",
            "as an option of the ensemble a fit runs" }, uq.load_plugin, plugin("clash"))
end
refused({ "uq.load_plugin", "libtest_plugin_null_preset.so: thrust_controller 'null_preset': "
          .. "preset 1 ('stiff'): values[1].v ('gain'): expected an array of n numbers, got NULL" },
        uq.load_plugin, plugin("null_preset"))
refused({ "uq.load_plugin", "abi_minor: expected a minor version 0 to", "got -1" },
        uq.load_plugin, plugin("negative_minor"))
assert(type(uq.disturbance.define) == "function", "uq.disturbance.define is still the API's")

-- contained in a run: the run fails with the component's name and why
uq.load_plugin(plugin("faulty"))
uq.load_plugin(plugin("wild_gust"))
uq.load_plugin(plugin("wild_fit"))
local hover = math.sqrt(0.429 * 9.80665 / (4 * 8.05e-6))
local function fly(controller, disturbance)
  return uq.simulate { plant = uq.plant.quadrotor { rotor_speeds = { hover, hover, hover, hover } },
                       controller = controller, disturbance = disturbance, duration = 1,
                       floor = -1e6 }
end
local function failed(run, ...)
  assert(run.status == "failed", "status " .. run.status)
  for _, want in ipairs { ... } do
    assert(run.reason:find(want, 1, true), string.format("%q lacks %q", run.reason, want))
  end
end
local ol = uq.controller.openloop { speed = { hover, hover, hover, hover } }
failed(fly(uq.controller.faulty { mode = "nan", at = 0.25 }),
       "controller 'faulty': gave a non-finite command (omega_cmd1 = nan) at t = 0.25 s")
failed(fly(uq.controller.faulty { mode = "silent", at = 0.25 }),
       "controller 'faulty': failed (it gave no reason) at t = 0.25 s")
local garbage = fly(uq.controller.faulty { mode = "garbage", at = 0.25 })
failed(garbage, "controller 'faulty': xxxx", "at t = 0.25 s")
assert(#garbage.reason < 600, "an unterminated message is cut at its buffer")
failed(fly(ol, uq.disturbance.wild_gust { mode = "nan" }),
       "disturbance 'wild_gust': gave a non-finite force (force[2] = nan) at t = 0.099 s")
failed(fly(ol, uq.disturbance.wild_gust { mode = "inf" }),
       "disturbance 'wild_gust': gave a non-finite torque (torque[3] = -inf)")
failed(fly(ol, uq.disturbance.wild_gust { mode = "huge" }), "non-finite state (", "= inf)")
failed(fly(ol, uq.disturbance.wild_gust { mode = "silent" }),
       "disturbance 'wild_gust': failed (it gave no reason) at t = 0.099 s")
failed(fly(ol, uq.disturbance.wild_gust { mode = "garbage" }), "disturbance 'wild_gust': xxx")
refused({ "simulate", "wild_gust: refused its parameters" }, fly, ol,
        uq.disturbance.wild_gust { mode = "create_silent" })
local ok, msg = pcall(fly, ol, uq.disturbance.wild_gust { mode = "create_garbage" })
assert(not ok and msg:find("wild_gust: xxx", 1, true) and #msg < 600, msg)

-- in an ensemble, a misbehaving sample fails with that reason; the others stand
local xi = uq.uniform(0, 1, "at")
local mc = uq.scenario { plant = uq.plant.quadrotor { rotor_speeds = { hover, hover, hover, hover } },
                         controller = ol, duration = 0.5, floor = -1e6,
                         disturbance = uq.disturbance.wild_gust { mode = "nan", at = 0.2 + xi } }
  :montecarlo { samples = 20, outputs = { "rz" } }
local failures = mc:failures()
assert(#failures > 0 and mc.done == 20 - #failures and mc.done > 0, tostring(mc))
assert(failures[1].reason:find("disturbance 'wild_gust': gave a non-finite force", 1, true),
       failures[1].reason)
assert(mc:mean("rz", 0.1) == mc:mean("rz", 0.1), "the done samples' statistics are numbers")

-- surrogate methods: a fit that fails says so, one that answers NaN is refused
local f = function(a) return a end
refused({ "uq.pce", "wild_fit: refused the samples" }, uq.pce, f, { xi },
        { method = "wild_fit", mode = "silent", samples = 10 })
local okg, msgg = pcall(uq.pce, f, { xi }, { method = "wild_fit", mode = "garbage",
                                           samples = 10 })
assert(not okg and msgg:find("wild_fit: xxx", 1, true) and #msgg < 700, msgg)
local function wild(mode) return uq.pce(f, { xi }, { method = "wild_fit", mode = mode,
                                                     samples = 10 }) end
-- refused by the fit: what the host reads without asking again
refused({ "uq.pce", "wild_fit: gave the value nan at germ point 1 of 1, xi = (0) for output y; "
          .. "expected a finite number" }, wild, "nan_eval")
refused({ "uq.pce", "wild_fit: gave the mean 1 and variance nan for output y; expected a "
          .. "finite mean and a variance of at least 0" }, wild, "nan_moments")
refused({ "uq.pce", "wild_fit: gave the mean 1 and variance -1 for output y" }, wild,
        "negative_variance")
refused({ "uq.pce", "wild_fit: gave an expansion of 1000000 terms in 1 germs for output y; "
          .. "expected at most 200000 terms" }, wild, "huge_expansion")
refused({ "uq.pce", "wild_fit: gave an expansion of 1 terms without its degrees for output y" },
        wild, "null_degrees")
refused({ "uq.pce", "wild_fit: gave an expansion of 1 terms without its coefficients" }, wild,
        "null_coefficients")
refused({ "uq.pce", "wild_fit: gave degree -3 of germ 1 in term 1 for output y; expected "
          .. "degrees 0 to 1000" }, wild, "negative_degree")
refused({ "uq.pce", "wild_fit: gave the coefficient nan of term 1 for output y; expected finite "
          .. "coefficients whose squares sum to a finite number" }, wild, "nan_coefficient")
refused({ "uq.pce", "wild_fit: gave the validation error -1 for output y; expected a number of "
          .. "at least 0, or NaN for none" }, wild, "negative_validation")

-- a plan beyond what an ensemble may be given; a text cut at its buffer
refused({ "uq.pce", "wild_fit: gave the plan of 2147483647 samples and level 0; expected 0 to "
          .. "100000000 samples" }, uq.pce, f, { xi }, { method = "wild_fit", mode = "wild_plan" })
uq.quiet(true)
local planned = uq.pce(f, { xi }, { method = "wild_fit", mode = "long_warning", samples = 10 })
uq.quiet(false)
assert(#planned.warning == 511 and planned.warning == string.rep("w", 511),
       "an unterminated warning is cut at its buffer")
-- a warning is kept as text (so that a study file holds it as shown); a
-- condition number below 1 is none a matrix has
uq.quiet(true)
local rude = uq.pce(f, { xi }, { method = "wild_fit", mode = "control_warning", samples = 10 })
uq.quiet(false)
assert(rude.warning == "bad??[1m? fit", "a warning made text: " .. rude.warning)
local rude_path = os.tmpname()
rude:save(rude_path)
assert(uq.load(rude_path).warning == rude.warning, "the warning saved and loaded")
os.remove(rude_path)
refused({ "uq.pce", "wild_fit: gave the condition number 0.5; expected one >= 1 (or nan: none)" },
        wild, "low_condition")

-- refused by the query: NaN away from the origin, wherever a query draws
local far = wild("nan_away_from_origin")
assert(far:mean("y") == 1 and far:var("y") == 0, "its own moments stand")
local nan_far = "wild_fit: gave the value nan at germ point "
refused({ "quantile: " .. nan_far, "for output y; expected a finite number" }, far.quantile,
        far, "y", 0.5)
refused({ "probability: " .. nan_far }, far.probability, far, "y", ">", 0.5)
refused({ "sample: " .. nan_far }, far.sample, far, "y")
refused({ "pdf: " .. nan_far }, far.pdf, far, "y")
refused({ "eval: wild_fit: gave the value nan at germ point 2 of 2, xi = (0.9) for output y" },
        far.eval, far, { { 0.1 }, { 0.9 } })
assert(far:eval({ 0.1 }).y == 1, "a value where it is finite")
-- Sobol indices beyond [0, 1], or a first order above the total
for mode, gave in pairs { sobol_five = "first 5 and total 5", sobol_negative = "first -1 and total -1",
                          sobol_nan = "first nan and total nan" } do
  refused({ "sobol: wild_fit: gave the Sobol indices " .. gave .. " of input at for output y; "
            .. "expected indices in [0, 1]" }, function() return wild(mode):sobol("y") end)
end
refused({ "sobol: wild_fit: gave the Sobol indices first 0.6 and total 0.4 of input at",
          "expected a first-order index at most the total" },
        function() return wild("first_above_total"):sobol("y") end)
-- within rounding of their range (1e-12): clipped into it
local rounded = wild("rounded_variance")
assert(rounded:var("y") == 0 and rounded:std("y") == 0, "a variance of -1e-14 is 0")
local S = wild("rounded_sobol"):sobol("y")
assert(S.first.at == 1 and S.total.at == 1, "indices of 1 + 1e-13 are 1")
-- the good expansion: tostring reads it
assert(tostring(rounded):find("y: 1 term, degree 0", 1, true), tostring(rounded))

-- saved bytes: more than the buffer holds, or none, fail r:save
local dir = check.tempdir()
refused({ "save", "wild_fit: save gave 4100 bytes into a buffer of 4" },
        function() return wild("save_overflow"):save(dir .. "/overflow.h5") end)
refused({ "save", "wild_fit: save gave 0 bytes; expected at least one" },
        function() return wild("save_empty"):save(dir .. "/empty.h5") end)
-- an expansion refused after a load, as after a fit
local path = dir .. "/huge.h5"
assert(wild("load_huge_expansion"):save(path) == path)
refused({ "uq.load", "wild_fit: gave an expansion of 1000000 terms in 1 germs for output y" },
        uq.load, path)
-- a plot that meets a refused answer while it writes its CSV gives its files up
local series = uq.scenario { plant = uq.plant.quadrotor { rotor_speeds = { hover, hover, hover, hover } },
                             controller = ol, duration = 0.2, floor = -1e6,
                             disturbance = uq.disturbance.sine_gust { amplitude = { 0.1 * xi, 0, 0 } } }
  :surrogate { method = "wild_fit", mode = "sobol_five", samples = 10, outputs = { "rx" } }
if os.execute("command -v gnuplot > /dev/null") then
  refused({ "uq.plot.sobol: wild_fit: gave the Sobol indices first 5 and total 5 of input at for "
            .. "output rx at t = 0" }, uq.plot.sobol,
          { result = series, output = "rx", csv = dir .. "/sobol.csv", file = dir .. "/sobol.svg" })
  local listing = io.popen("ls -A " .. dir):read("a")
  assert(not listing:find("sobol", 1, true), "files left behind: " .. listing)
else
  print("hostile_plugins: gnuplot not on PATH, the plot's refusal not checked")
end
os.execute("rm -rf " .. dir)

assert(before.status == "completed" and #before:times() == 11, "the run made before")
print("hostile_plugins: all checks passed")
