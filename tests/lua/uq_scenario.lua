-- The seed's scenario (v = 1 m/s, phi_max = 30 deg, Eq. 27 corrected, six
-- standard-normal germs): PCE of order 2 and 3 on 300 Latin-hypercube
-- samples against Monte Carlo on 1000 runs. Where the PCE's leave-one-out
-- error says the surrogate holds (LOO < 0.02), its std of r_x, r_y, r_z
-- agrees with Monte Carlo's within 4 of MC's standard errors. Also: the
-- stochastic space's order, metrics as outputs (and named as the only ones
-- kept), one or two threads giving
-- the same numbers, and the CSV exports.

local near = require("check").near
local xi = {}
for k = 1, 6 do xi[k] = uq.normal(0, 1, "xi" .. k) end
local s = uq.scenario {
  plant = uq.plant.quadrotor {},
  controller = uq.controller.mpc { phi_max = 30 },
  disturbance = uq.disturbance.sine_gust {
    amplitude = { 0.2 + 0.1 * xi[1], 0.2 + 0.1 * xi[2], 0.2 + 0.1 * xi[3] },
    frequency = { math.pi + 0.3 * xi[4], math.pi + 0.3 * xi[5], math.pi + 0.3 * xi[6] } },
  waypoints = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 }, { 2, 2, 1 }, { 1, 2, 1 }, { 1, 1, 1 } },
  speed = 1,
}
local inputs = s:inputs()
assert(#inputs == 6, "six inputs")
for k = 1, 6 do
  assert(inputs[k].name == "xi" .. k and inputs[k].germ == "normal", inputs[k].name)
end

-- plant parameters are random inputs too; the order is plant, controller,
-- disturbance, by parameter and element; one input used twice counts once
local m = uq.normal(0.429, 0.01)
local shared = uq.uniform(0.9, 1.1, "gain")
local s2 = uq.scenario {
  plant = uq.plant.quadrotor { mass = m, inertia = { 2.238e-3, uq.normal(2.986e-3, 1e-4), 4.804e-3 },
                               k_w = shared },
  controller = uq.controller.mpc {},
  disturbance = uq.disturbance.sine_gust { amplitude = { shared, 0.2 + 0.1 * xi[1], 0.2 } },
  waypoints = { { 1, 1, 0 }, { 1, 1, 1 } }, speed = 1,
}
local names = {}
for k, i in ipairs(s2:inputs()) do names[k] = i.name end
assert(table.concat(names, " ") == "quadrotor.mass quadrotor.inertia[2] gain xi1",
       table.concat(names, " "))
assert(s2.plant.mass == m and tostring(s2.plant.inertia[2]) == "normal(0.002986, 0.0001)",
       "bound elements show their input")
local p2 = s2:pce { order = 1, samples = 12, outputs = { "rz" } }
assert(p2.done == 12 and #p2:inputs() == 4, tostring(p2))

-- Under the sanitizers (MAVUQ_SANITIZED) Monte Carlo runs 200 times: the
-- same checks on standard errors 2.2 times wider (the PCE's runs, which
-- decide where its LOO holds, are the same).
local out = { "rx", "ry", "rz" }
local mc_runs = os.getenv("MAVUQ_SANITIZED") and 200 or 1000
local mc = s:montecarlo { samples = mc_runs, seed = 2, outputs = out }
assert(mc.done == mc_runs, tostring(mc))
-- the order 2 fit is the order 3 one's runs refitted (r:refit runs nothing
-- and fits as s:pce does on the same design)
local fits = { [3] = s:pce { order = 3, samples = 300, design = "lhs", seed = 1, outputs = out } }
fits[2] = fits[3]:refit { order = 2 }
for _, order in ipairs { 2, 3 } do
  local p = fits[order]
  assert(p.done == 300 and p.nterms == (order == 2 and 28 or 84), tostring(p))
  for _, ch in ipairs(out) do
    local sp, loo = p:std(ch), p:loo(ch)
    local sm, se = mc:std(ch)
    local worst_z, worst_rel, max_loo, held, worst_all = 0, 0, 0, 0, 0
    for k = 2, #sp do
      local z = math.abs(sp[k] - sm[k]) / se[k]
      worst_all = math.max(worst_all, math.abs(sp[k] - sm[k]) / sm[k])
      max_loo = math.max(max_loo, loo[k])
      if loo[k] < 0.02 then
        held = held + 1
        worst_z = math.max(worst_z, z)
        worst_rel = math.max(worst_rel, math.abs(sp[k] - sm[k]) / sm[k])
      end
    end
    print(string.format("order %d %s: LOO < 0.02 at %d of %d times, there max |std diff| = "
                        .. "%.2f SE (%.1f %%); over all times max %.1f %%, max LOO %.2f",
                        order, ch, held, #sp - 1, worst_z, 100 * worst_rel, 100 * worst_all,
                        max_loo))
    assert(held >= 150, order .. " " .. ch .. ": the surrogate holds at " .. held .. " times")
    assert(worst_z <= 4, string.format("order %d %s: PCE std off by %.2f SE", order, ch, worst_z))
  end
end

-- in an ensemble the controller is designed on the nominal vehicle: a
-- random mass leaves the mpc (no integral action) an altitude offset
-- proportional to the mass error, and the pid's integral removes it
local function climb(ctrl)
  local sc = uq.scenario { plant = uq.plant.quadrotor { mass = uq.normal(0.429, 0.03, "m") },
                           controller = uq.controller[ctrl] {}, waypoints = { { 0, 0, 0 }, { 0, 0, 1 } },
                           speed = 1, duration = 12 }
  return sc:pce { order = 2, samples = 12, outputs = { "rz" } }
end
local mpc_m, pid_m = climb("mpc"), climb("pid")
local final = function(r, xi) local z = r:eval({ xi }).rz return z[#z] - 1 end
near(final(mpc_m, 0), 0, 1e-6, "mpc, nominal mass: no offset")
local o1, o2, om1 = final(mpc_m, 1), final(mpc_m, 2), final(mpc_m, -1)
assert(o1 < -0.05, "a heavier vehicle sinks under the nominal mpc: " .. o1)
near(o2 / o1, 2, 0.05, "the offset doubles with the mass error")
near(om1 / o1, -1, 0.05, "a lighter vehicle rises as much")
assert(math.abs(final(pid_m, 2)) < 0.01 * math.abs(o2), "the pid's integral removes the offset")

-- metrics are outputs too (of the order 2 fit above)
local p = fits[2]
names = {}
for _, name in ipairs(p:metrics()) do names[name] = true end
assert(names.rmse_x and names.iadu_phi and names.max_tilt, "metrics listed")
local m_rmse, mc_rmse = p:mean("rmse_x"), mc:mean("rmse_x")
local _, se_rmse = mc:mean("rmse_x")
print(string.format("RMSE(r_x) mean: PCE %.5f, MC %.5f (SE %.5f)", m_rmse, mc_rmse, se_rmse))
assert(math.abs(m_rmse - mc_rmse) < 4 * se_rmse, "RMSE(r_x) mean: PCE vs MC")
local S = p:sobol("rmse_x")
assert(S.first.xi1 > 0 and S.total.xi1 >= S.first.xi1 - 1e-12, "Sobol of a metric")

-- one or two threads: the same numbers, bit for bit
local a = s:pce { order = 1, samples = 14, seed = 9, threads = 1, outputs = { "ry" } }
local b = s:pce { order = 1, samples = 14, seed = 9, threads = 2, outputs = { "ry" } }
for _, t in ipairs { 1.0, 4.0, 7.5 } do
  local ca, cb = a:coefficients("ry", t), b:coefficients("ry", t)
  for j = 1, #ca do assert(ca[j] == cb[j], "coefficient " .. j .. " at " .. t .. " s") end
end
local m1 = s:montecarlo { samples = 16, seed = 4, threads = 1, outputs = { "rz" } }
local m2 = s:montecarlo { samples = 16, seed = 4, threads = 2, outputs = { "rz" } }
local v1, v2 = m1:std("rz"), m2:std("rz")
for k = 1, #v1 do assert(v1[k] == v2[k], "MC std at sample " .. k) end

-- outputs may name metrics: the channels named, then the metrics named
-- alone, each sample's value the one kept beside every metric
local some = s:montecarlo { samples = 16, seed = 4, outputs = { "iadu_phi", "rz", "rmse_x" } }
assert(table.concat(some:outputs(), " ") == "rz iadu_phi rmse_x",
       table.concat(some:outputs(), " "))
assert(some:mean("rmse_x") == m1:mean("rmse_x") and some:std("iadu_phi") == m1:std("iadu_phi"),
       "a metric kept alone has the values kept beside every metric")
local rz_some = some:mean("rz")
for k = 1, #rz_some do assert(rz_some[k] == m1:mean("rz")[k], "r_z mean at sample " .. k) end
assert(not pcall(some.mean, some, "max_tilt"), "a metric not named is not kept")
local only = s:pce { order = 1, samples = 14, outputs = { "rmse_z" } }
assert(table.concat(only:outputs(), " ") == "rmse_z", table.concat(only:outputs(), " "))

-- CSV exports: moments over time, and every sample with its inputs
local path = os.tmpname()
a:write_csv(path, { "ry" })
local lines = {}
for line in io.lines(path) do lines[#lines + 1] = line end
assert(lines[1] == "t,ry_mean,ry_std,ry_loo" and #lines == #a:times() + 1, lines[1])
a:write_samples(path)
lines = {}
for line in io.lines(path) do lines[#lines + 1] = line end
os.remove(path)
assert(lines[1]:find("^sample,state,xi:xi1,xi:xi2,xi:xi3,xi:xi4,xi:xi5,xi:xi6,xi1,"), lines[1])
assert(lines[1]:find(",rmse_x,", 1, true) and lines[1]:find(",ry@0.01,", 1, true), "columns")
assert(#lines == 15 and lines[2]:find("^1,done,"), "one line per sample")
print("uq_scenario.lua: all checks passed")
