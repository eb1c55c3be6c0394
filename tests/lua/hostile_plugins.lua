-- hostile_plugins.lua - plugins that misbehave are refused or contained,
-- each with a message that names the component and what it did: an entry
-- that is data, a name of the API, NaN and infinite outputs, a huge force,
-- failures without a message or with one that is not terminated, and
-- surrogate methods that answer NaN. What was made before still works.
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
refused({ "uq.pce", "wild_fit: gave a non-finite answer for output y",
          "value nan at the germs' origin" }, uq.pce, f, { xi },
        { method = "wild_fit", mode = "nan_eval", samples = 10 })
refused({ "uq.pce", "wild_fit: gave a non-finite answer for output y", "variance nan" },
        uq.pce, f, { xi }, { method = "wild_fit", mode = "nan_moments", samples = 10 })

assert(before.status == "completed" and #before:times() == 11, "the run made before")
print("hostile_plugins: all checks passed")
