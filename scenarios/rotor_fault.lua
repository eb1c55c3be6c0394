-- rotor_fault.lua - the probability that the seed's mission fails when a
-- rotor loses effectiveness at a random time by a random amount: rotor 2
-- of the hexarotor (the Firefly, under the PID, which is not told) with
-- severity s uniform in [0, 1] from onset t0 uniform in [1, 6] s, the
-- mission at 1 m/s without gust. The mission fails when the vehicle loses
-- its height, RMSE(r_z) above 0.5 m (the floor is put out of reach, so that
-- a falling vehicle's run completes and counts). Monte Carlo beside a
-- Kriging surrogate of RMSE(r_z) fitted to fewer runs and refined near the
-- threshold, each probability with its interval; then the quadrotor by
-- Monte Carlo for contrast. RMSE(r_z) is flat until the rotor can no longer
-- carry its share and then climbs by two orders of magnitude: a cliff that
-- a stationary Gaussian process fits poorly. On 150 runs refined by 150
-- the Kriging says 0.36 [0.13, 0.65] where 1000 Monte Carlo runs say 0.090
-- [0.074, 0.109]: here the surrogate is no substitute, and its interval
-- does not cover the answer either.
--
--   mavuq scenarios/rotor_fault.lua [quick] [runs=N] [threads=N]
--
-- "quick" uses 100 Monte Carlo runs and 40 for the surrogate and checks
-- that the answers are probabilities within their intervals and that the
-- quadrotor fails more often than the hexarotor; ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local runs = tonumber(seed.setting("runs", quick and 100 or 1000))
local fit_runs = quick and 40 or 150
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
local kr = hex:surrogate { method = "kriging", samples = fit_runs, seed = 2, threads = threads,
                           outputs = { "rmse_z" } }
local Pk, lok, hik, how = kr:probability("rmse_z", ">", threshold, { refine = fit_runs })
show(string.format("hexarotor, Kriging of %d runs, refined by up to %d", fit_runs, fit_runs), Pk,
     lok, hik, how.method)
print(string.format("  the surrogate's answer is %.1f times Monte Carlo's; its interval %s "
                    .. "Monte Carlo's", Pk / P, (lok <= hi and lo <= hik) and "meets"
                    or "misses"))

local quad = mission("quadrotor")
local qmc = quad:montecarlo { samples = runs, seed = 1, threads = threads, outputs = {} }
local Pq, loq, hiq = qmc:probability("rmse_z", ">", threshold)
show(string.format("quadrotor, Monte Carlo of %d runs", runs), Pq, loq, hiq, "Wilson")
seed.check(Pq > P, "the quadrotor fails more often than the hexarotor")
