-- Models written in Lua and plugins loaded from Lua: a constant force
-- defined in Lua and the test plugin "push" each move the open-loop hovering
-- vehicle by F/m t^2/2; a random input bound to the Lua model's parameter
-- gives std(r_x) = sigma_F/m t^2/2; bad models and bad plugins are refused
-- naming the model or the file, and the state survives.

local check = require "check"
local near, refused = check.near, check.refused

local wind = uq.disturbance.define {
  name = "steady", doc = "a constant force in the ground frame",
  params = { { name = "force", default = { 0, 0, 0 }, unit = "N", min = -100, max = 100,
               doc = "the force" } },
  force = function(t, state, p) return p.force[1], p.force[2], p.force[3] end,
}
assert(uq.disturbance.steady == wind, "the constructor is under uq.disturbance")

local q = uq.plant.quadrotor { position = { 0, 0, 10 } }
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
q.rotor_speeds = { w, w, w, w }
local hold = uq.controller.openloop { speed = { w, w, w, w } }
local T, F = 2, { 0.3, -0.2, 0.1 }

local function fly(dist)
  local run = uq.simulate { plant = q, controller = hold, disturbance = dist, duration = T }
  assert(run.status == "completed", run.reason)
  return run:final()
end

local last = fly(wind { force = F })
near(last.rx, F[1] / q.mass * T ^ 2 / 2, 1e-9, "Lua force: r_x")
near(last.ry, F[2] / q.mass * T ^ 2 / 2, 1e-9, "Lua force: r_y")
near(last.rz - 10, F[3] / q.mass * T ^ 2 / 2, 1e-9, "Lua force: r_z")

-- a random input on the Lua model's parameter, in an ensemble
local sigma = 0.05
local s = uq.scenario { plant = q, controller = hold, duration = T,
                        disturbance = wind { force = { uq.normal(0.3, sigma, "Fx"), 0, 0 } } }
assert(s:inputs()[1].name == "Fx", "the input's name")
local p = s:pce { order = 1, samples = 4, threads = 2, outputs = { "rx" } }
near(p:std("rx", T), sigma / q.mass * T ^ 2 / 2, 1e-9, "std of r_x")
near(p:mean("rx", T), 0.3 / q.mass * T ^ 2 / 2, 1e-9, "mean of r_x")

-- bad Lua models: the run fails naming the model
local function failed_with(force, want)
  local name = "bad" .. tostring(math.random(1, 1e9))
  local bad = uq.disturbance.define { name = name, force = force }
  local run = uq.simulate { plant = q, controller = hold, disturbance = bad {}, duration = 0.1 }
  assert(run.status == "failed", "a bad model flew")
  for _, text in ipairs(want) do
    assert(run.reason:find(text, 1, true), string.format("%q lacks %q", run.reason, text))
  end
  assert(run.reason:find(name, 1, true), "the reason names the model: " .. run.reason)
end
failed_with(function() return 1, "x", 3 end, { "value 2", "finite number", "got string" })
failed_with(function() return 1, 0 / 0, 3 end, { "value 2", "got nan" })
failed_with(function() return 1, 2 end, { "expected 3, 6 or 9 numbers", "got 2 values" })
failed_with(function() error("no wind today") end, { "no wind today" })

refused({ "uq.disturbance.define: option 'force': expected a function, got nil" },
        uq.disturbance.define, { name = "nofun" })
refused({ "uq.disturbance.define: option 'name': expected a string of at most 63 bytes, got nil" },
        uq.disturbance.define, { force = print })
refused({ "uq.disturbance.define: params[1]: option 'default': expected a number or an array " ..
          "of 1 to 16 numbers, got nil" },
        uq.disturbance.define, { name = "x1", force = print, params = { { name = "k" } } })
refused({ "uq.disturbance.define: no option 'parms' (did you mean 'params'?) (options: name, " ..
          "doc, params, init, force)" }, uq.disturbance.define,
        { name = "x1", force = print, parms = { { name = "k", default = 1 } } })
refused({ "uq.disturbance.define: params[1]: no option 'units' (did you mean 'unit'?) " ..
          "(options: name, default, unit, min, max, doc)" }, uq.disturbance.define,
        { name = "x1", force = print, params = { { name = "k", default = 1, units = "m" } } })
refused({ "uq.disturbance.define", "already registered" }, uq.disturbance.define,
        { name = "steady", force = print })
refused({ "uq.disturbance.define", "not an identifier" }, uq.disturbance.define,
        { name = "2fast", force = print })

-- plugins: by name through MAVUQ_PLUGIN_PATH, then by path; refusals
local dir = os.getenv("MAVUQ_TEST_PLUGINS")
assert(dir, "MAVUQ_TEST_PLUGINS names the test plugins' directory")
local info = uq.load_plugin("libtest_plugin_push")
assert(info.kind == "disturbance" and info.name == "push" and info.origin:find(dir, 1, true),
       "loaded by name from MAVUQ_PLUGIN_PATH")
local listed = uq.plugins()
assert(#listed == 1 and listed[1].name == "push" and listed[1].version == "0.1", "uq.plugins()")
last = fly(uq.disturbance.push { force = F })
near(last.rx, F[1] / q.mass * T ^ 2 / 2, 1e-9, "plugin force: r_x")
refused({ "uq.load_plugin", "already registered" }, uq.load_plugin,
        dir .. "/libtest_plugin_push.so")
refused({ "uq.load_plugin", "not a mavuq plugin", "mavuq_plugin" }, uq.load_plugin,
        dir .. "/libtest_plugin_no_entry.so")
refused({ "uq.load_plugin", "ABI version " .. (uq.abi_version + 41),
          "ABI version " .. uq.abi_version }, uq.load_plugin,
        dir .. "/libtest_plugin_wrong_abi.so")
refused({ "uq.load_plugin", "not a loadable shared object" }, uq.load_plugin,
        dir .. "/../CMakeFiles/../Makefile")
refused({ "uq.load_plugin", "no plugin 'nosuch.so'" }, uq.load_plugin, "nosuch")

-- a list of disturbances: their forces add, each keeps its random inputs
local G = { 0.1, 0.25, -0.05 }
local both = fly { wind { force = F }, uq.disturbance.push { force = G } }
near(both.rx, (F[1] + G[1]) / q.mass * T ^ 2 / 2, 1e-9, "two disturbances: r_x")
near(both.ry, (F[2] + G[2]) / q.mass * T ^ 2 / 2, 1e-9, "two disturbances: r_y")
near(both.dist_fx, F[1] + G[1], 1e-12, "the recorded sum of the forces")
near(both.wind_x, 0, 0, "no wind recorded from forces")
local listed2 = uq.scenario { plant = q, controller = hold, duration = T,
  disturbance = { wind { force = F }, uq.disturbance.push { force = { uq.normal(0, sigma), 0, 0 } } } }
assert(listed2:inputs()[1].name == "push.force[1]", "an input of the second disturbance")
near(listed2:pce { order = 1, samples = 4, outputs = { "rx" } }:std("rx", T),
     sigma / q.mass * T ^ 2 / 2, 1e-9, "std from the second disturbance")
assert(tostring(listed2):find("disturbance steady + push", 1, true), tostring(listed2))
refused({ "scenario", "disturbance[2]", "expected a disturbance model", "got plant" }, uq.scenario,
        { plant = q, controller = hold, duration = T, disturbance = { wind {}, q } })
refused({ "scenario", "disturbance", "1 to 8 disturbance models", "got 0" }, uq.scenario,
        { plant = q, controller = hold, duration = T, disturbance = {} })

-- two disturbances of one component: their inputs' names say which entry
local twice = uq.scenario { plant = q, controller = hold, duration = T, disturbance = {
  uq.disturbance.push { force = { uq.normal(0, sigma), 0, 0 } },
  uq.disturbance.push { force = { uq.normal(0, 2 * sigma), 0, 0 } } } }
local names2 = twice:inputs()
assert(names2[1].name == "disturbance[1].push.force[1]" and
       names2[2].name == "disturbance[2].push.force[1]", names2[1].name .. ", " .. names2[2].name)
local S2 = twice:pce { order = 1, samples = 6, outputs = { "rx" } }:sobol("rx", T).first
near(S2["disturbance[1].push.force[1]"], 0.2, 1e-9, "first-order index of the first entry")
near(S2["disturbance[2].push.force[1]"], 0.8, 1e-9, "first-order index of the second entry")
-- s.disturbance of a list is a copy: changing it does not reach the scenario
local copy = twice.disturbance
copy[3] = q
assert(#twice.disturbance == 2 and tostring(twice):find("push + push", 1, true), "list copied")

-- the disturbances see times that never decrease, and a failure at the last
-- recorded time fails the run
local last_t, back, late = -1, 0, 0
local probe = uq.disturbance.define { name = "probe", force = function(t)
  if t < last_t then back = back + 1 end
  last_t = t
  if t >= 1 then
    late = late + 1
    if late == 2 then error("second call at the end") end
  end
  return 0, 0, 0 end }
local probed = uq.simulate { plant = q, controller = hold, disturbance = probe {}, duration = 1 }
assert(back == 0, back .. " steps back in time")
assert(probed.status == "failed" and probed.reason:find("second call at the end", 1, true),
       probed.status .. ": " .. probed.reason)

-- a failure names the component that failed, even with an empty message
local mute = uq.disturbance.define { name = "mute",
  force = function(t) if t > 0.1 then error("") end return 0, 0, 0 end }
local quiet_run = uq.simulate { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
                                disturbance = mute {}, waypoints = { { 0, 0, 0 }, { 0, 0, 1 } },
                                speed = 1 }
assert(quiet_run.status == "failed" and quiet_run.reason:find("disturbance 'mute': ", 1, true),
       quiet_run.reason)

-- an error object keeps its own words (__tostring) in the failure's reason
local E = setmetatable({}, { __tostring = function() return "my error object" end })
local tab = uq.disturbance.define { name = "tab", force = function() error(E) end }
local tab_run = uq.simulate { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
                              disturbance = tab {}, waypoints = { { 0, 0, 0 }, { 0, 0, 1 } },
                              speed = 1 }
assert(tab_run.reason:find("my error object", 1, true), tab_run.reason)
local ok, msg = pcall(uq.montecarlo, function() error(E) end, { uq.normal(0, 1) }, { samples = 2 })
assert(not ok and msg:find("f failed at the nominal point: my error object", 1, true), msg)

-- the state survives all that
assert(#uq.plugins() == 1 and uq.disturbance.steady == wind, "state intact")
print("lua_models.lua: all checks passed")
