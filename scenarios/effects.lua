-- effects.lua - which effect matters for the seed's mission? The mission
-- (v = 1 m/s, phi_max = 20 deg, the MPC of DESIGN section 5) flown with
-- each plant variant under each disturbance model; the five indexes of the
-- seed's Table 2 tabulated beside the reference model's, with the change
-- that neglecting the effect makes.
--
--   mavuq scenarios/effects.lua [quick] [runs=N] [out=DIR]
--
-- The reference is the most complete model: the AR Drone 2 with its rotor
-- dynamics, the gyroscopic term, rotor drag with blade flapping and body
-- drag (preset "ardrone2_aero", whose aerodynamic coefficients are assumed
-- values, see mavuq(7)). Each other variant leaves one effect out; the last
-- is the seed's own model, with no aerodynamics at all. Then the reference
-- with a sensor between it and the MPC (noisy: every state measured at 100
-- Hz with small noise; kalman: position at 10 Hz with 5 cm of noise,
-- filtered with an accelerometer), and other airframes with the
-- reference's aerodynamic coefficients (quadrotor plus, the Firefly
-- hexarotor, the coaxial X8 octorotor; the MPC keeps its default weights,
-- set for the AR Drone 2). Deterministic disturbances are flown once (a
-- sensor with noise by Monte Carlo all the same); random ones (the seed's gust, Dryden
-- turbulence, the gust with a torque) by Monte Carlo with the same runs for
-- every variant (common random numbers), so that a change is read from
-- paired differences: mean change +- its standard error. Writes
-- effects.csv. "quick" flies 6 runs per random disturbance (ctest runs it
-- so, with self-checks; 3 under the sanitizers, MAVUQ_SANITIZED).

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local runs = tonumber(seed.setting("runs", quick and (seed.sanitized and 3 or 6) or 100))
local dir = seed.out_dir()
local speed, phi_max = 1, 20

local variants = {
  { name = "reference", plant = {} },
  { name = "no gyroscopic term", plant = { gyroscopic = "off" } },
  { name = "ideal rotors", plant = { rotors = "ideal" } },
  { name = "no rotor drag/flapping", plant = { rotor_drag = 0, flapping_height = 0 } },
  { name = "no body drag", plant = { body_drag = 0 } },
  { name = "seed model (no aero)", plant = { preset = "ardrone2" } },
  -- what the controller sees: the reference vehicle with a sensor
  { name = "sensed, noisy", plant = {}, sensor = function()
      return uq.sensor.noisy { position_std = { 0.01, 0.01, 0.01 },
                               velocity_std = { 0.02, 0.02, 0.02 },
                               attitude_std = { 2e-3, 2e-3, 2e-3 },
                               rate_std = { 5e-3, 5e-3, 5e-3 }, rate = 100 } end },
  { name = "sensed, Kalman", plant = {}, sensor = function()
      return uq.sensor.kalman { position_std = { 0.05, 0.05, 0.05 }, rate = 10,
                                acceleration_std = { 0.5, 0.5, 0.5 } } end },
  -- other airframes, with the reference's aerodynamic coefficients
  { name = "quadrotor plus", plant = { layout = "plus" } },
  { name = "hexarotor (Firefly)", kind = "hexarotor", plant = {} },
  { name = "octorotor coaxial X8", kind = "octorotor", plant = { layout = "coaxial_x8" } },
}

-- n standard-normal germs named prefix1..prefixn.
local function germs(n, prefix)
  local xi = {}
  for k = 1, n do xi[k] = uq.normal(0, 1, prefix .. k) end
  return xi
end

-- Each disturbance is a function making fresh models (random ones with
-- their germs), and whether it is random.
local disturbances = {
  { name = "none", make = function() return nil end },
  { name = "seed gust (Eq. 27)", random = true,
    make = function() return seed.gust() end },
  { name = "steady wind 3 m/s", make = function()
      return uq.disturbance.wind { velocity = { 3, 0, 0 } } end },
  { name = "1-cosine gust 4 m/s", make = function()
      return uq.disturbance.one_cosine { amplitude = 4, direction = { 0, 1, 0 }, start = 4,
                                         duration = 2 } end },
  { name = "Dryden, mean 2 m/s", random = true, make = function()
      return uq.disturbance.dryden { mean = { 2, 0, 0 }, speed = 3, modes = 4,
                                      xi = germs(12, "d") } end },
  { name = "gust + torque", random = true, make = function()
      local tau = germs(6, "tau")
      local amplitude, frequency = {}, {}
      for i = 1, 3 do
        amplitude[i] = 2e-3 + 1e-3 * tau[i]
        frequency[i] = math.pi + 0.3 * tau[3 + i]
      end
      return { seed.gust(), uq.disturbance.sine_gust { acts_on = "torque", amplitude = amplitude,
                                                       frequency = frequency } } end },
}

-- The aerodynamic coefficients of the reference, given to other airframes.
local aero = { "rotor_drag", "flapping_height", "body_drag" }

-- The scenario of variant v under disturbance d.
local function scenario(v, d)
  local p = {}
  if v.kind then
    local reference = uq.plant.quadrotor { preset = "ardrone2_aero" }
    for _, k in ipairs(aero) do p[k] = reference[k] end
  else
    p.preset = "ardrone2_aero"
  end
  for k, x in pairs(v.plant) do p[k] = x end
  return uq.scenario {
    plant = uq.plant[v.kind or "quadrotor"](p),
    controller = uq.controller.mpc { phi_max = phi_max },
    disturbance = d.make(),
    sensor = v.sensor and v.sensor(),
    waypoints = seed.waypoints, speed = speed,
  }
end

-- The five indexes of variant v under d: per run (random d, or a sensor
-- with noise) or one run.
local function indexes(v, d)
  local s = scenario(v, d)
  local out = {}
  if d.random or v.sensor then
    local r = s:montecarlo { samples = runs, seed = 7, outputs = {} }
    seed.check(r.done == runs, string.format("%s, %s: %d of %d runs done", v.name, d.name,
                                             r.done, runs))
    for _, m in ipairs(seed.metrics) do out[m] = r:sample(m) end
  else
    local run = s:run()
    seed.check(run.status == "completed", v.name .. ", " .. d.name .. ": " .. run.reason)
    local metrics = run:metrics()
    for _, m in ipairs(seed.metrics) do out[m] = { metrics[m] } end
  end
  return out
end

-- Mean of x, and of x - ref with its standard error (0 for single runs).
local function paired(x, ref)
  local n, mx, md = #x, 0, 0
  for i = 1, n do
    mx = mx + x[i] / n
    md = md + (x[i] - (ref[i] or ref[1])) / n
  end
  local ss = 0
  for i = 1, n do ss = ss + (x[i] - (ref[i] or ref[1]) - md) ^ 2 end
  local se = n > 1 and math.sqrt(ss / (n - 1) / n) or 0
  return mx, md, se
end

local csv_path = dir .. "/effects.csv"
local csv = assert(io.open(csv_path, "w"))
csv:write("disturbance,variant,runs")
for _, m in ipairs(seed.metrics) do csv:write(",", m, ",d_", m, ",se_", m) end
csv:write("\n")

print(string.format("the seed's mission at v = %g m/s, phi_max = %g deg; random disturbances by "
                    .. "%d Monte Carlo runs (common random numbers)", speed, phi_max, runs))
print("each cell: the index, then the change from the reference [+- SE of the change]")
local t0 = uq.clock()
for _, d in ipairs(disturbances) do
  print(string.format("\n%s%s", d.name, d.random and string.format(" (%d runs)", runs) or ""))
  print(string.format("  %-24s %20s %20s %20s %20s %20s", "variant", "RMSE(r_x) [m]", "RMSE(r_y) [m]",
                      "RMSE(r_z) [m]", "IADU(phi) [deg]", "IADU(F) [N]"))
  local ref
  for _, v in ipairs(variants) do
    local x = indexes(v, d)
    ref = ref or x
    local cells = {}
    csv:write(string.format("%s,%s,%d", d.name, v.name, #x[seed.metrics[1]]))
    for _, m in ipairs(seed.metrics) do
      local mean, diff, se = paired(x[m], ref[m])
      seed.check(mean >= 0 and mean == mean, string.format("%s, %s: %s = %g", v.name, d.name, m, mean))
      if v == variants[1] then
        cells[#cells + 1] = string.format("%20.4f", mean)
      elseif d.random or v.sensor then
        cells[#cells + 1] = string.format("%8.4f %+6.4f[%.4f]", mean, diff, se)
      else
        cells[#cells + 1] = string.format("%11.4f %+8.4f", mean, diff)
      end
      csv:write(string.format(",%.6g,%.6g,%.3g", mean, diff, se))
    end
    csv:write("\n")
    print(string.format("  %-24s %s", v.name, table.concat(cells, " ")))
  end
end
csv:close()
print(string.format("\n%d variants x %d disturbances in %.1f s", #variants, #disturbances,
                    uq.clock() - t0))
seed.check(seed.check_file(csv_path, "disturbance,variant,runs,rmse_x") ==
           1 + #variants * #disturbances, "one row per variant and disturbance")
print("table written to " .. csv_path)
