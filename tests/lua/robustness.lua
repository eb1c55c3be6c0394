-- Inputs that once broke the binding: ensembles of scenarios without a
-- disturbance, long model descriptions, many inputs or repeated columns,
-- non-finite outputs, a Lua model that replaces its state tables, random
-- inputs given to settings, and the row and column of a bad table entry.

local check = require "check"
local near, refused = check.near, check.refused

-- an ensemble of a scenario without a disturbance: random mass, open loop
-- at fixed rotor speeds: r_z(t) = 10 + (4 k_f w^2 / m - g) t^2 / 2
local w = 380
local q = uq.plant.quadrotor { mass = uq.normal(0.429, 0.01, "m"), position = { 0, 0, 10 },
                               rotor_speeds = { w, w, w, w } }
local s = uq.scenario { plant = q, controller = uq.controller.openloop { speed = { w, w, w, w } },
                        duration = 1 }
local p = s:pce { order = 3, samples = 20, outputs = { "rz" } }
local mc = s:montecarlo { samples = 20, outputs = { "rz" } }
assert(p and p.done == 20 and mc and mc.done == 20, "results of a scenario without a disturbance")
local at = function(m) return 10 + (4 * q.k_f * w * w / m - q.g) / 2 end
near(p:eval({ 1 }).rz[101], at(0.439), 1e-5, "the surrogate at xi = 1 (order 3 of 1/m)")

-- a long description
local rows = {}
for k = 1, 60 do rows[k] = { k, 300, 300, 300, 300 + k } end
local text = tostring(uq.controller.openloop { schedule = rows })
assert(text:find("{60, 300, 300, 300, 360}}}", 1, true), text:sub(-60))

-- many inputs, repeated columns
local xs = {}
for k = 1, 60 do xs[k] = uq.uniform(0, 1) end
local many = uq.montecarlo(function(...) return select("#", ...) end, xs, { samples = 3 })
assert(many:mean("y") == 60, "60 inputs reach f")
local arr = uq.montecarlo(function(x) return { x, 2 * x } end, { xs[1] }, { samples = 5 })
local names = {}
for k = 1, 40 do names[k] = "y" end
local path = os.tmpname()
arr:write_csv(path, names)
local header = io.lines(path)()
os.remove(path)
local cols = select(2, header:gsub(",", ",")) + 1
assert(cols == 1 + 40 * 4, "40 repeated series: " .. cols .. " columns")

-- non-finite outputs are refused, naming the sample
refused({ "uq.montecarlo", "f returned nan", "sample" }, uq.montecarlo,
        function(x) return x > 0.5 and 0 / 0 or x end, { xs[1] }, { samples = 20 })

-- a Lua model that replaces its state tables still flies
local odd = uq.disturbance.define {
  name = "odd", force = function(t, st) st.r = 5; st.v = nil; return 0, 0, 0 end }
local run = uq.simulate { plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
                          disturbance = odd {}, duration = 0.05 }
assert(run.status == "completed", run.reason)

-- settings take no random inputs; a bad table entry names its row and column
refused({ "scenario", "duration", "got a random input" }, uq.scenario,
        { plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
          duration = uq.normal(1, 0.1) })
refused({ "openloop", "schedule[2][3]", "got -1" }, uq.controller.openloop,
        { schedule = { { 0, 1, 1, 1, 1 }, { 1, 1, -1, 1, 1 } } })
print("robustness.lua: all checks passed")
