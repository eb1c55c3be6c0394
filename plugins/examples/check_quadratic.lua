-- check_quadratic.lua FORCE_PLUGIN SURROGATE_PLUGIN: the example surrogate
-- (quadratic.so) loaded and used from Lua, against the analytic moments of
-- a hover under a random constant force (constant_force.so): r(t) - r(0) =
-- F/m t^2/2 is linear in F, which the quadratic surface holds exactly.
-- Run by test_out_of_tree.sh with the installed mavuq.
local force_plugin, surrogate_plugin = assert(arg[1]), assert(arg[2])
uq.quiet(true)
uq.load_plugin(force_plugin)
local info = uq.load_plugin(surrogate_plugin)
assert(info.kind == "surrogate" and info.name == "quadratic", "kind " .. tostring(info.kind))
local listed = false
for _, c in ipairs(uq.components()) do
  listed = listed or (c.kind == "surrogate" and c.name == "quadratic" and c.origin == surrogate_plugin)
end
assert(listed, "uq.components() does not list the surrogate with its file")
assert(uq.surrogate.quadratic, "no constructor uq.surrogate.quadratic")
local ok, msg = pcall(uq.surrogate.quadratic, { cross = "of" })
assert(not ok and tostring(msg):find("cross", 1, true) and tostring(msg):find("'on', 'off'", 1, true),
       "a bad option: " .. tostring(msg))

local mu, sd, lo, hi = 0.3, 0.05, 0, 0.2
local q = uq.plant.quadrotor { position = { 0, 0, 10 } }
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
q.rotor_speeds = { w, w, w, w }
local s = uq.scenario {
  plant = q, controller = uq.controller.openloop { speed = { w, w, w, w } },
  disturbance = uq.disturbance.constant_force {
    force = { uq.normal(mu, sd, "Fx"), 0, uq.uniform(lo, hi, "Fz") } },
  duration = 2,
}
local r = s:surrogate { method = uq.surrogate.quadratic { cross = "on" }, samples = 30,
                        outputs = { "rx", "rz" } }
assert(r.kind == "response surface" and r.method == "quadratic",
       tostring(r.kind) .. " " .. tostring(r.method))
local t, m = 2, q.mass
local k = t * t / (2 * m)
local checks = {
  { "mean rx", r:mean("rx", t), mu * k },
  { "std rx", r:std("rx", t), sd * k },
  { "mean rz", r:mean("rz", t) - 10, (lo + hi) / 2 * k },
  { "std rz", r:std("rz", t), (hi - lo) / math.sqrt(12) * k },
}
for _, c in ipairs(checks) do
  local err = math.abs(c[2] - c[3])
  assert(err < 1e-9, string.format("%s = %.15g, want %.15g", c[1], c[2], c[3]))
  print(string.format("%-8s %.12f  analytic %.12f  error %.1e", c[1], c[2], c[3], err))
end
local so = r:sobol("rx", t)
assert(math.abs(so.first.Fx - 1) < 1e-9 and math.abs(so.total.Fz) < 1e-9, "Sobol indices of rx")
-- it gives no expansion and no error of its own: printed, the result has
-- no line for the outputs it tells nothing of
local text = tostring(r)
assert(text:find("response surface (quadratic), 30 samples", 1, true) and not text:find("\n"),
       "printed: " .. text)
-- it has no validation op: the host's 10-fold cross-validation, about 0 on an exact fit
local cv = r:loo("rx", t)
assert(cv >= 0 and cv < 1e-12, "cross-validation error " .. cv)
-- and no save and load: a study file keeps its samples, and loading refits them
local file = os.tmpname()
r:save(file)
local loaded = uq.load(file)
os.remove(file)
assert(loaded.method == "quadratic" and loaded:mean("rx", t) == r:mean("rx", t) and
       loaded:std("rz", t) == r:std("rz", t), "the saved fit, loaded: method " ..
       tostring(loaded.method) .. ", mean rx " .. loaded:mean("rx", t))
-- the same runs refitted by the built-in PCE give the same moments
local p = r:refit { method = "pce_regression", order = 1 }
assert(math.abs(p:mean("rx", t) - r:mean("rx", t)) < 1e-9, "the refit by a PCE")
print("quadratic surrogate: all checks passed")
