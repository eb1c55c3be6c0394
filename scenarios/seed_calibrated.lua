-- seed_calibrated.lua - the MPC tuned to the seed's Table 2. The seed does
-- not publish its tuning; this fits it, within physically sensible bounds,
-- to the means of its 9 cells x 5 indexes (RMSE of r_x, r_y, r_z, IADU of
-- phi and F) by uq.calibrate (Levenberg-Marquardt), each index weighted by
-- the inverse of the seed's value (relative residuals), on the gust at its
-- nominal values:
--   q_position, q_velocity per axis, as log10, within 10^-3 .. 10^4 and
--     10^-3 .. 10^3 (the input weight r_thrust held at its default 2: only
--     the weights' ratios shape the MPC);
--   the attitude gains kp, kd of roll and pitch, within 50 .. 1000 1/s^2
--     and 6 .. 100 1/s;
--   the horizon (10 or 20 periods) and the preview ("hold",
--     "hold_velocity"), each pair fitted in turn, the best kept.
-- It prints the fit and every cell as ours, the seed's and their ratio for
-- the fit, then for the preset uq.controller.mpc { preset = "seed_table2" }
-- (the values this found, kept in mpc.c) the Monte Carlo means of each cell
-- beside the seed's, which cells lie within 25 %, the seed's claims
-- checked again (RMSE falls with phi_max, IADU(phi) grows with it, the
-- tunnel widens with v), and a PCE against Monte Carlo on r_x (Fig. 4).
--
--   mavuq scenarios/seed_calibrated.lua [quick] [runs=N] [out=DIR]
--
-- "quick" fits one pair from the preset's values with few evaluations and
-- runs 8 Monte Carlo samples a cell; ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"
uq.quiet(true)
local quick = seed.flag("quick")
local runs = tonumber(seed.setting("runs", quick and 8 or 100))
local dir = seed.out_dir()

local names = { "qx", "qy", "qz", "vx", "vy", "vz", "kp", "kd" }
local bounds = { qx = { -3, 4 }, qy = { -3, 4 }, qz = { -3, 4 }, vx = { -3, 3 }, vy = { -3, 3 },
                 vz = { -3, 3 }, kp = { math.log(50, 10), 3 }, kd = { math.log(6, 10), 2 } }

-- The MPC of parameters p (log10 values, horizon, preview) at phi_max.
local function controller(p, phi_max)
  return uq.controller.mpc {
    phi_max = phi_max, horizon = p.horizon, preview = p.preview,
    q_position = { 10 ^ p.qx, 10 ^ p.qy, 10 ^ p.qz },
    q_velocity = { 10 ^ p.vx, 10 ^ p.vy, 10 ^ p.vz },
    kp_attitude = { 10 ^ p.kp, 10 ^ p.kp, 25 }, kd_attitude = { 10 ^ p.kd, 10 ^ p.kd, 8 } }
end

-- The 45 indexes of Table 2 flown by controller maker c(phi_max), at the
-- gust's nominal values; a run that fails gives ten times the seed's.
local nominal_gust = uq.disturbance.sine_gust {}
local function table2(c)
  local out = {}
  for _, cell in ipairs(seed.table2) do
    local run = uq.scenario { plant = uq.plant.quadrotor {}, controller = c(cell[2]),
                              disturbance = nominal_gust, waypoints = seed.waypoints,
                              speed = cell[1] }:run()
    local m = run:metrics()
    for k, name in ipairs(seed.metrics) do
      out[#out + 1] = run.status == "completed" and m[name] or 10 * cell[2 + k]
    end
  end
  return out
end

local targets, weights = {}, {}
for _, cell in ipairs(seed.table2) do
  for k = 1, 5 do
    targets[#targets + 1] = cell[2 + k]
    weights[#weights + 1] = 1 / cell[2 + k]
  end
end

-- the preset's own values, as log10 (the start of a quick fit)
local preset = uq.controller.mpc { preset = "seed_table2" }
local start = { qx = math.log(preset.q_position[1], 10), qy = math.log(preset.q_position[2], 10),
                qz = math.log(preset.q_position[3], 10), vx = math.log(preset.q_velocity[1], 10),
                vy = math.log(preset.q_velocity[2], 10), vz = math.log(preset.q_velocity[3], 10),
                kp = math.log(preset.kp_attitude[1], 10), kd = math.log(preset.kd_attitude[1], 10) }

local pairs_to_fit = quick and { { preset.horizon, preset.preview } }
                     or { { 10, "hold" }, { 10, "hold_velocity" }, { 20, "hold" },
                          { 20, "hold_velocity" } }
-- the cost of Table 2 at log10 values p (with horizon and preview)
local function cost(p)
  local y, c = table2(function(phi) return controller(p, phi) end), 0
  for i = 1, #y do c = c + (weights[i] * (y[i] - targets[i])) ^ 2 / 2 end
  return c
end
local preset_p = { horizon = preset.horizon, preview = preset.preview }
for k, v in pairs(start) do preset_p[k] = v end
local preset_cost = cost(preset_p)
print(string.format("the preset: cost %.4f", preset_cost))

local best
local t0 = uq.clock()
for _, pair in ipairs(pairs_to_fit) do
  local horizon, preview = pair[1], pair[2]
  local fit = uq.calibrate {
    model = function(p)
      p.horizon, p.preview = horizon, preview
      return table2(function(phi) return controller(p, phi) end)
    end,
    parameters = bounds, start = not quick and { qx = 1, qy = 1, qz = 1, vx = 0, vy = 0, vz = 0,
                                                 kp = 2.6, kd = 1.5 } or start,
    targets = targets, weights = weights, max_evaluations = quick and 20 or 400 }
  print(string.format("horizon %d, preview %-13s cost %.4f (%d runs of Table 2, %s)", horizon,
                      preview, fit.cost, fit.evaluations, fit.status))
  if not best or fit.cost < best.fit.cost then
    best = { fit = fit, horizon = horizon, preview = preview }
  end
end
print(string.format("fitted in %.0f s; best: horizon %d, preview %s", uq.clock() - t0,
                    best.horizon, best.preview))
local p = {}
for _, n in ipairs(names) do p[n] = best.fit.parameters[n] end
p.horizon, p.preview = best.horizon, best.preview
print(string.format("  q_position = { %.4g, %.4g, %.4g }, q_velocity = { %.4g, %.4g, %.4g }",
                    10 ^ p.qx, 10 ^ p.qy, 10 ^ p.qz, 10 ^ p.vx, 10 ^ p.vy, 10 ^ p.vz))
print(string.format("  kp_attitude = { %.4g, %.4g, 25 }, kd_attitude = { %.4g, %.4g, 8 }",
                    10 ^ p.kp, 10 ^ p.kp, 10 ^ p.kd, 10 ^ p.kd))

print(string.format("  (the preset's cost %.4f; the fit's %.4f)", preset_cost, best.fit.cost))
seed.check(not quick or best.fit.cost <= preset_cost + 1e-12,
           "the fit from the preset's values raised the cost")

-- every cell, ours against the seed's: y (45 values) in rows; returns how
-- many RMSE cells lie within 25 % of the seed's
local function print_table(title, y)
  print(title)
  print(string.format("%5s %4s  %-22s %-22s %-22s %-22s %-22s", "v", "phi",
                      table.unpack(seed.metric_labels)))
  local within, rmse_within = 0, 0
  for i, cell in ipairs(seed.table2) do
    local parts = {}
    for k = 1, 5 do
      local ours, theirs = y[(i - 1) * 5 + k], cell[2 + k]
      local ratio = ours / theirs
      parts[k] = string.format("%7.3f %7.3f %5.2f", ours, theirs, ratio)
      if seed.within_25(ours, theirs) then
        within = within + 1
        if k <= 3 then rmse_within = rmse_within + 1 end
      end
    end
    print(string.format("%5.1f %4d  %-22s %-22s %-22s %-22s %-22s", cell[1], cell[2],
                        table.unpack(parts)))
  end
  print(string.format("  (ours, seed, ratio) within 25 %%: %d of 45 cells, %d of the 27 RMSE "
                      .. "cells", within, rmse_within))
  return rmse_within
end
print_table("the fit, gust at its nominal values:", table2(function(phi)
  return controller(p, phi)
end))

-- the preset: Monte Carlo means of every cell under the random gust
local csv = assert(io.open(dir .. "/seed_calibrated.csv", "w"))
csv:write("v,phi_max," .. table.concat(seed.metrics, ",") .. "\n")
local means, by_cell = {}, {}
for i, cell in ipairs(seed.table2) do
  local s = uq.scenario { plant = uq.plant.quadrotor {},
                          controller = uq.controller.mpc { preset = "seed_table2",
                                                           phi_max = cell[2] },
                          disturbance = seed.gust(), waypoints = seed.waypoints, speed = cell[1] }
  local mc = s:montecarlo { samples = runs, seed = 3, outputs = { "rx" } }
  by_cell[i] = mc
  local row = { cell[1], cell[2] }
  for k, name in ipairs(seed.metrics) do
    means[(i - 1) * 5 + k] = mc:mean(name)
    row[#row + 1] = string.format("%.6g", mc:mean(name))
  end
  csv:write(table.concat(row, ","), "\n")
end
csv:close()
local rmse_cells = print_table(string.format("the preset seed_table2, means of %d Monte Carlo "
                                             .. "runs a cell:", runs), means)
seed.check(rmse_cells >= 24, rmse_cells .. " of the 27 RMSE cells within 25 % of the seed's")

-- the seed's claims under the preset
local function m(i, k) return means[(i - 1) * 5 + k] end
local falls = m(4, 1) >= m(5, 1) and m(5, 1) >= m(6, 1) and m(7, 1) >= m(8, 1)
              and m(8, 1) >= m(9, 1)
local grows = m(4, 4) <= m(5, 4) and m(7, 4) <= m(8, 4) and m(8, 4) <= m(9, 4)
print(string.format("RMSE(r_x) falls as phi_max grows (v = 1: %.3f, %.3f, %.3f; v = 2: %.3f, "
                    .. "%.3f, %.3f): %s", m(4, 1), m(5, 1), m(6, 1), m(7, 1), m(8, 1), m(9, 1),
                    falls and "yes" or "no"))
print(string.format("IADU(phi) grows with phi_max (v = 1: %.1f, %.1f, %.1f; v = 2: %.1f, %.1f, "
                    .. "%.1f deg): %s", m(4, 4), m(5, 4), m(6, 4), m(7, 4), m(8, 4), m(9, 4),
                    grows and "yes" or "no"))
local stds = {}
for _, i in ipairs { 3, 6, 9 } do -- phi_max = 30 at v = 0.5, 1, 2
  local sd, t, n = by_cell[i]:std("rx"), by_cell[i]:times(), 0
  local sum = 0
  for k = 1, #t do
    if t[k] <= 5.5 then sum, n = sum + sd[k], n + 1 end
  end
  stds[#stds + 1] = sum / n
end
print(string.format("the tunnel widens with v (mean std of r_x over the first 5.5 s at "
                    .. "phi_max = 30: %.4f, %.4f, %.4f m at v = 0.5, 1, 2): %s", stds[1],
                    stds[2], stds[3], (stds[1] < stds[2] and stds[2] < stds[3]) and "yes" or "no"))

-- Fig. 4 under the preset: a PCE of r_x against the Monte Carlo at v = 1
local s = uq.scenario { plant = uq.plant.quadrotor {},
                        controller = uq.controller.mpc { preset = "seed_table2" },
                        disturbance = seed.gust(), waypoints = seed.waypoints, speed = 1 }
local pce = s:pce { order = 2, samples = quick and 60 or 200, outputs = { "rx" } }
local both = seed.share_within(pce, by_cell[6], "rx")
print(string.format("Fig. 4 at v = 1: the PCE (order 2, %d runs) of r_x within 3 SE of %d MC "
                    .. "runs, mean and std, at %.1f %% of the times", quick and 60 or 200, runs,
                    100 * both))
seed.check(#by_cell == 9 and both >= 0, "the comparison ran")
print("table written to " .. dir .. "/seed_calibrated.csv")
