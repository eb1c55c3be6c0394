-- turbulence.lua - how many Karhunen-Loeve modes does a PCE of a flight in
-- Dryden turbulence need? A hover (mpc, the AR Drone 2 with its assumed
-- aerodynamics, ardrone2_aero) in turbulence of mean 2 m/s past the vehicle
-- at V = 3 m/s, flown by Monte Carlo under realisation "kl" with 1, 2, 4 and
-- 8 modes per axis and under "noise", the exact Dryden process, which needs
-- no germs. For r_x and r_z at the end: the median, the robust spread
-- (interquartile range / 1.349, the std of a normal) and the std with its
-- standard error.
--
--   mavuq scenarios/turbulence.lua [quick] [runs=N] [out=DIR]
--
-- The response is heavy-tailed: in strong gusts the airspeed exceeds what
-- phi_max allows against the drag and the vehicle is blown off, so the std
-- is dominated by a few runs while the robust spread follows the bulk.
-- Writes turbulence.csv; "quick" flies 40 runs each (ctest runs it so; 20
-- under the sanitizers, MAVUQ_SANITIZED).

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local runs = tonumber(seed.setting("runs", quick and (seed.sanitized and 20 or 40) or 2000))
local dir = seed.out_dir()
local duration, outputs = 5, { "rx", "rz" }

local function scenario(dryden)
  dryden.mean, dryden.speed = { 2, 0, 0 }, 3
  return uq.scenario {
    plant = uq.plant.quadrotor { preset = "ardrone2_aero" }, controller = uq.controller.mpc {},
    disturbance = uq.disturbance.dryden(dryden),
    waypoints = { { 0, 0, 1 }, { 0, 0, 1.5 } }, speed = 0.5, duration = duration,
  }
end

local cases = {}
for _, modes in ipairs { 1, 2, 4, 8 } do
  local xi = {}
  for k = 1, 3 * modes do xi[k] = uq.normal(0, 1, "xi" .. k) end
  cases[#cases + 1] = { name = string.format("kl, %d modes", modes),
                        s = scenario { realisation = "kl", modes = modes, xi = xi } }
end
cases[#cases + 1] = { name = "noise", s = scenario { realisation = "noise" } }

local csv_path = dir .. "/turbulence.csv"
local csv = assert(io.open(csv_path, "w"))
csv:write("realisation,output,median,robust_spread,std,se_std\n")
print(string.format("hover in Dryden turbulence (mean 2 m/s, V = 3 m/s), %d Monte Carlo runs "
                    .. "each, at t = %g s", runs, duration))
print(string.format("  %-14s %-4s %10s %14s %18s", "realisation", "", "median", "robust spread",
                    "std +- SE"))
for _, c in ipairs(cases) do
  local mc = c.s:montecarlo { samples = runs, seed = 11, outputs = outputs }
  seed.check(mc.done == runs, string.format("%s: %d of %d runs done", c.name, mc.done, runs))
  for _, o in ipairs(outputs) do
    local q1, med, q3 = mc:quantile(o, 0.25, duration), mc:quantile(o, 0.5, duration),
                        mc:quantile(o, 0.75, duration)
    local spread = (q3 - q1) / 1.349
    local sd, se = mc:std(o, duration)
    seed.check(spread > 0 and sd > 0 and q1 <= med and med <= q3,
               string.format("%s, %s: quartiles %g %g %g, std %g", c.name, o, q1, med, q3, sd))
    print(string.format("  %-14s %-4s %10.4f %14.4f %10.4f +- %.4f", c.name, o, med, spread, sd,
                        se))
    csv:write(string.format("%s,%s,%.6g,%.6g,%.6g,%.3g\n", c.name, o, med, spread, sd, se))
  end
end
csv:close()
seed.check(seed.check_file(csv_path, "realisation,output,median") == 1 + 2 * #cases,
           "two rows per realisation")
print("table written to " .. csv_path)
