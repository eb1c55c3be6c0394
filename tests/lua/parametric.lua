-- parametric.lua - every physical parameter of the quadrotor can be a random
-- input. Hovering open loop with balanced rotors, r_z(T) = r0 + (4 k_f w^2 / m
-- - g) T^2 / 2 depends on the mass and k_f only: the scenario's PCE matches
-- the PCE of that formula over the same inputs, and the inertias, k_tau,
-- tau_rotor and the arm length, random too, get the formula's Sobol indices
-- (all but zero: what the regression aliases of 1/m). The formula's PCE
-- takes the inputs in the scenario's order (its parameters' order), so both
-- fits see the same design points.
local check = require "check"

local T, r0, w = 2, 10, 360
local mass = uq.normal(0.429, 0.01, "mass")
local kf = uq.normal(8.05e-6, 4e-7, "k_f")
local others = {
  uq.uniform(2.1e-3, 2.4e-3, "Jx"), uq.uniform(2.8e-3, 3.2e-3, "Jy"),
  uq.uniform(4.5e-3, 5.1e-3, "Jz"), uq.uniform(2.2e-7, 2.6e-7, "k_tau"),
  uq.uniform(4e-3, 5.5e-3, "tau_rotor"), uq.uniform(0.17, 0.19, "arm_length"),
}
local s = uq.scenario {
  plant = uq.plant.quadrotor {
    mass = mass, k_f = kf, inertia = { others[1], others[2], others[3] }, k_tau = others[4],
    tau_rotor = others[5], arm_length = others[6], position = { 0, 0, r0 },
    rotor_speeds = { w, w, w, w } },
  controller = uq.controller.openloop { speed = { w, w, w, w } },
  duration = T,
}
assert(#s:inputs() == 8, "eight random inputs")
local p = s:pce { order = 2, outputs = { "rz" } }

local g = s.plant.g
local in_order = { mass, others[6], others[1], others[2], others[3], kf, others[4], others[5] }
for k, i in ipairs(s:inputs()) do
  assert(tostring(in_order[k]):find(i.name, 1, true), i.name .. " is input " .. k)
end
local f = uq.pce(function(m, _, _, _, _, k) return r0 + (4 * k * w * w / m - g) * T * T / 2 end,
                 in_order, { order = 2 })
check.near(p:mean("rz", T), f:mean("y"), 1e-9, "mean of r_z")
check.near(p:std("rz", T), f:std("y"), 1e-9, "std of r_z")
local S, Sf = p:sobol("rz", T), f:sobol("y")
for _, i in ipairs(s:inputs()) do
  check.near(S.total[i.name], Sf.total[i.name], 1e-9, i.name .. ": ST")
end
for _, n in ipairs { "Jx", "Jy", "Jz", "k_tau", "tau_rotor", "arm_length" } do
  assert(S.total[n] < 1e-5, n .. ": total index " .. S.total[n])
end
assert(S.first.mass + S.first.k_f > 0.99, "mass and k_f explain the variance")
print(string.format("parametric: std(r_z) %.6f m (formula %.6f m), S_mass %.3f, S_kf %.3f",
                    p:std("rz", T), f:std("y"), S.first.mass, S.first.k_f))
