-- Surrogate methods as components, from Lua: the built-in PCE methods are
-- listed with their options; s:surrogate with pce_regression gives what
-- s:pce gives, bit for bit; a method is a name or a model of its options;
-- r:refit fits the same runs with another method or order; bad methods
-- and options are refused naming them.

local check = require "check"
local refused = check.refused
uq.quiet(true)

local listed = {}
for _, c in ipairs(uq.components()) do
  if c.kind == "surrogate" then listed[c.name] = c.origin end
end
assert(listed.pce_regression == "built-in" and listed.pce_projection == "built-in",
       "uq.components() lists the PCE methods")
assert(uq.surrogate.pce_regression and uq.surrogate.pce_projection, "uq.surrogate.<name>")
local m = uq.surrogate.pce_regression { order = 3 }
assert(m.order == 3 and m.truncation == 1, tostring(m))
assert(tostring(m):find("pce_regression surrogate", 1, true), tostring(m))
refused({ "uq.surrogate", "no surrogate named 'pce_regresion'", "did you mean 'pce_regression'" },
        function() return uq.surrogate.pce_regresion end)

-- a scenario with three random inputs: its PCE by the shorthand and by the
-- general call are the same
local q = uq.plant.quadrotor { mass = uq.normal(0.429, 0.01, "m") }
local s = uq.scenario {
  plant = q, controller = uq.controller.pid {},
  disturbance = uq.disturbance.one_cosine { amplitude = uq.uniform(1, 2, "Vm"),
                                            start = uq.uniform(0.5, 1, "t0") },
  waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1 }
local opts = { order = 2, samples = 40, seed = 3, outputs = { "rz" } }
local a = s:pce(opts)
local b = s:surrogate { method = "pce_regression", order = 2, samples = 40, seed = 3,
                        outputs = { "rz" } }
local c = s:surrogate { method = uq.surrogate.pce_regression { order = 2 }, samples = 40,
                        seed = 3, outputs = { "rz" } }
assert(a.kind == "pce" and a.method == "pce_regression" and b.method == "pce_regression", a.kind)
for _, r in ipairs { b, c } do
  for _, t in ipairs { 0.5, 1.5, 2.5 } do
    assert(r:mean("rz", t) == a:mean("rz", t) and r:std("rz", t) == a:std("rz", t) and
           r:loo("rz", t) == a:loo("rz", t), "s:surrogate differs from s:pce at t = " .. t)
  end
  assert(r:sobol("rmse_z").total.Vm == a:sobol("rmse_z").total.Vm, "Sobol indices")
end
assert(a.nterms == 10 and a.cond and a.cond >= 1, tostring(a))

-- refit: another order on the same runs, without simulating
local r3 = a:refit { order = 3 }
assert(r3.samples == 40 and r3.nterms == 20 and r3.method == "pce_regression", tostring(r3))
refused({ "refit", "no parameter 'samples'", "options of pce_regression: order, truncation" },
        a.refit, a, { order = 3, samples = 10 })
refused({ "refit", "pce_regression", "expected at least P = 56 samples", "got 40" }, a.refit, a,
        { order = 5 })
refused({ "refit", "design", "method 'pce_projection' fits by quadrature", "'lhs'" }, a.refit,
        a, { method = "pce_projection" })
local mc = s:montecarlo { samples = 30, seed = 4, outputs = { "rz" } }
assert(mc.method == nil and mc.nterms == nil and mc.cond == nil, "Monte Carlo has no method")
local fromc = mc:refit { order = 1 }
assert(fromc.method == "pce_regression" and fromc.samples == 30, tostring(fromc))

-- projection: s:pce on a quadrature design; s:surrogate refuses a sampling one
local t = s:pce { order = 2, design = "tensor", outputs = { "rz" } }
assert(t.method == "pce_projection" and t.samples == 27 and t.cond == nil, tostring(t))
refused({ "scenario:surrogate", "design", "fits by quadrature", "got 'lhs'" }, s.surrogate, s,
        { method = "pce_projection", order = 2 })

-- bad calls name what is wrong
-- without a method: auto, or the classic PCE where an order is set
local chooser = s:surrogate { samples = 30, outputs = { "rz" } }
assert(chooser.method == "auto" and chooser.samples == 30, tostring(chooser))
local classic = s:surrogate { order = 1, samples = 30, outputs = { "rz" } }
assert(classic.method == "pce_regression", tostring(classic))
refused({ "scenario:surrogate", "method", "no surrogate named 'krigeage'" }, s.surrogate, s,
        { method = "krigeage" })
refused({ "scenario:surrogate", "no parameter 'ordr'", "did you mean 'order'" }, s.surrogate, s,
        { method = "pce_regression", ordr = 2 })
refused({ "scenario:surrogate", "no parameter 'zzzz'", "options of pce_regression: order, "
          .. "truncation", "of the ensemble: samples, design, level, seed, threads" },
        s.surrogate, s, { method = "pce_regression", zzzz = 2 })
refused({ "scenario:surrogate", "order", "expected a whole number in [0, 30]", "got -1" },
        s.surrogate, s, { method = "pce_regression", order = -1 })
refused({ "scenario:surrogate", "method", "got plant" }, s.surrogate, s,
        { method = uq.plant.quadrotor {} })
print("surrogates: ok")
