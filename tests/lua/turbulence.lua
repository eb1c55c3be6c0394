-- turbulence.lua - Dryden turbulence through scenarios: the noise
-- realisation's Monte Carlo spread of the wind matches sigma (no random
-- input needed), is reproducible from the seed and the same on any number
-- of threads and when enriched; the Karhunen-Loeve realisation under a PCE keeps most of
-- sigma^2 and never more; a PCE refuses the noise realisation.
local check = require "check"

local sigma_u = 1.45
local function scenario(dryden)
  return uq.scenario {
    plant = uq.plant.quadrotor { preset = "ardrone2_aero" }, controller = uq.controller.mpc {},
    disturbance = uq.disturbance.dryden(dryden),
    waypoints = { { 0, 0, 1 }, { 0, 0, 1.5 } }, speed = 0.5, duration = 3,
  }
end

-- 400 runs, 100 under the sanitizers (MAVUQ_SANITIZED): the same checks
-- on standard errors twice as wide
local runs = os.getenv("MAVUQ_SANITIZED") and 100 or 400
local noise = scenario { mean = { 2, 0, 0 }, speed = 3, realisation = "noise" }
local mc = noise:montecarlo { samples = runs, seed = 3, threads = 2, outputs = { "wind_x" } }
local sd, se = mc:std("wind_x", 2)
print(string.format("noise: std(wind_x) = %.3f +- %.3f m/s, sigma_u = %.2f", sd, se, sigma_u))
check.near(sd, sigma_u, 4 * se, "noise: std of the wind")
check.near(mc:mean("wind_x", 2), 2, 4 * sd / math.sqrt(runs), "noise: mean of the wind")
local again = noise:montecarlo { samples = runs, seed = 3, threads = 1, outputs = { "wind_x" } }
assert(again:std("wind_x", 2) == sd, "the same seed gives the same runs on 1 thread as on 2")
-- enriched, the new runs draw the noise they would have drawn in one ensemble
local part = noise:montecarlo { samples = 20, seed = 3, outputs = { "wind_x" } }
local whole = noise:montecarlo { samples = 40, seed = 3, outputs = { "wind_x" } }
local joined = part:enrich { samples = 20 }
for i, w in ipairs(whole:sample("wind_x", 2)) do
  assert(joined:sample("wind_x", 2)[i] == w, "enriched noise run " .. i .. " differs")
end
local other = noise:montecarlo { samples = 40, seed = 4, outputs = { "wind_x" } }
assert(other:std("wind_x", 2) ~= whole:std("wind_x", 2), "another seed, other realisations")

local xi = {}
for k = 1, 12 do xi[k] = uq.normal(0, 1) end
local kl = scenario { mean = { 2, 0, 0 }, speed = 3, xi = xi }
local p = kl:pce { order = 1, outputs = { "wind_x" } }
local s = p:std("wind_x", 2)
print(string.format("kl, 4 modes: std(wind_x) = %.3f m/s", s))
assert(s <= sigma_u * (1 + 1e-9) and s > 0.9 * sigma_u, "kl keeps most of sigma, never more")

local mixed = scenario { mean = { uq.normal(2, 0.1), 0, 0 }, realisation = "noise" }
check.refused({ "scenario:pce", "dryden", "noise", "PCE" }, mixed.pce, mixed, { order = 1 })
print("turbulence: ok")
