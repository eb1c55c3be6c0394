-- rotor_fault.lua - the probability that the seed's mission fails when a
-- rotor loses effectiveness at a random time by a random amount: rotor 2
-- of the hexarotor (the Firefly, under the PID, which is not told) with
-- severity s uniform in [0, 1] from onset t0 uniform in [1, 6] s, the
-- mission at 1 m/s without gust. The mission fails when the vehicle loses
-- its height, RMSE(r_z) above 0.5 m (the floor is put out of reach, so that
-- a falling vehicle's run completes and counts). Monte Carlo beside a
-- surrogate fitted to fewer runs and refined near the threshold, each
-- probability with its interval; then the quadrotor by Monte Carlo for
-- contrast. RMSE(r_z) is flat until the rotor can no longer carry its
-- share and then climbs by two orders of magnitude (0.1 m to 40 m): the
-- surrogates fit its logarithm, a step of about 6 instead of 40 m, and
-- are asked P(log RMSE(r_z) > log 0.5), the same event. On 150 runs
-- refined by 150, the default method and the Kriging both say 0.099
-- [0.089, 0.11] where 1000 Monte Carlo runs say 0.090 [0.074, 0.109].
-- Fitted to RMSE(r_z) itself, a Kriging of the same runs said 0.36
-- [0.13, 0.65]: a stationary Gaussian process is over-confident across
-- a cliff (mavuq(7), kriging).
--
--   mavuq scenarios/rotor_fault.lua [quick] [runs=N] [threads=N]
--
-- "quick" uses 60 Monte Carlo runs and 20 for the default surrogate alone
-- (refined by up to 20) and checks
-- that the answers are probabilities within their intervals and that the
-- quadrotor fails more often than the hexarotor; ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local runs = tonumber(seed.setting("runs", quick and 60 or 1000))
local fit_runs = quick and 20 or 150
local threads = tonumber(seed.setting("threads", 0))
local threshold = 0.5

local function mission(plant)
  return uq.scenario {
    plant = uq.plant[plant] { fault = "loss", fault_rotor = 2,
                              fault_severity = uq.uniform(0, 1, "severity"),
                              fault_time = uq.uniform(1, 6, "onset") },
    controller = uq.controller.pid {}, waypoints = seed.waypoints, speed = 1, floor = -1e5 }
end

local function show(label, P, lo, hi, how)
  print(string.format("  %-54s %.3f  [%.3f, %.3f]  (%s)", label, P, lo, hi, how))
  seed.check(lo <= P and P <= hi and lo >= 0 and hi <= 1, label .. ": not a probability in "
             .. "its interval")
end

print(string.format("P(RMSE(r_z) > %.1f m), rotor 2 losing s ~ U(0, 1) from t0 ~ U(1, 6) s",
                    threshold))
local hex = mission("hexarotor")
local mc = hex:montecarlo { samples = runs, seed = 1, threads = threads, outputs = {} }
seed.check(#mc:failures() == 0, "a hexarotor run failed: " .. tostring((mc:failures()[1] or {}).reason))
local P, lo, hi = mc:probability("rmse_z", ">", threshold)
show(string.format("hexarotor, Monte Carlo of %d runs", runs), P, lo, hi, "Wilson")
-- the surrogates' model: one run of the hexarotor at a severity and an
-- onset, its log RMSE(r_z)
local function log_rmse_z(severity, onset)
  local run = uq.scenario {
    plant = uq.plant.hexarotor { fault = "loss", fault_rotor = 2, fault_severity = severity,
                                 fault_time = onset },
    controller = uq.controller.pid {}, waypoints = seed.waypoints, speed = 1, floor = -1e5 }:run()
  seed.check(run.status == "completed", "a hexarotor run: " .. tostring(run.reason))
  return math.log(run:metrics().rmse_z)
end
local inputs = { uq.uniform(0, 1, "severity"), uq.uniform(1, 6, "onset") }
for _, method in ipairs(quick and { "auto" } or { "auto", "kriging" }) do
  local r = uq.pce(log_rmse_z, inputs, { method = method, samples = fit_runs, seed = 2 })
  local Pk, lok, hik, how = r:probability("y", ">", math.log(threshold), { refine = fit_runs })
  show(string.format("hexarotor, %s of %d runs, refined by up to %d", method, fit_runs,
                     fit_runs), Pk, lok, hik, how.method)
  print(string.format("    %.2f times Monte Carlo's answer; its interval %s Monte Carlo's", Pk / P,
                      (lok <= hi and lo <= hik) and "meets" or "misses"))
end

local quad = mission("quadrotor")
local qmc = quad:montecarlo { samples = runs, seed = 1, threads = threads, outputs = {} }
local Pq, loq, hiq = qmc:probability("rmse_z", ">", threshold)
show(string.format("quadrotor, Monte Carlo of %d runs", runs), Pq, loq, hiq, "Wilson")
seed.check(Pq > P, "the quadrotor fails more often than the hexarotor")
