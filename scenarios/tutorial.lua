-- tutorial.lua - from a deterministic flight to uncertainty tunnels, the way
-- the README's first session goes; every step prints what it does.
--
--   mavuq scenarios/tutorial.lua [quick] [out=DIR]

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"
local quick = seed.flag("quick")
local dir = seed.out_dir()
local function step(text) print("\n== " .. text) end

step("1. the AR Drone 2 under the MPC flies the seed's square at 1 m/s, no wind")
local s = uq.scenario {
  plant = uq.plant.quadrotor { preset = "ardrone2" },
  controller = uq.controller.mpc { phi_max = 30 },
  waypoints = seed.waypoints, speed = 1,
}
local run = s:run()
print(run)
local m = run:metrics()
print(string.format("RMSE x, y, z = %.3f, %.3f, %.3f m; IADU(phi) = %.1f deg", m.rmse_x, m.rmse_y,
                    m.rmse_z, m.iadu_phi))

step("2. a gust with six random germs (the seed's Eq. 27)")
local gusty = seed.scenario(1, 30)
for _, i in ipairs(gusty:inputs()) do io.write(i.name, " ~ ", i.distribution, "  ") end
print()

step("3. a polynomial chaos expansion of the trajectory")
local p = gusty:pce { order = quick and 2 or 3, samples = quick and 40 or 300, seed = 1,
                      outputs = { "rx", "ry", "rz" } }
print(p)
print(string.format("at t = 4 s: r_x = %.3f +- %.3f m (LOO %.3f)", p:mean("rx", 4), p:std("rx", 4),
                    p:loo("rx", 4)))
print(string.format("RMSE(r_x) = %.3f +- %.3f m", p:mean("rmse_x"), p:std("rmse_x")))

step("4. which germ matters: first-order Sobol indices of r_x at t = 4 s")
local S = p:sobol("rx", 4)
for k = 1, 6 do io.write(string.format("xi%d %.2f  ", k, S.first["xi" .. k])) end
print()

step("5. Monte Carlo to check it")
local mc = gusty:montecarlo { samples = quick and 100 or 1000, seed = 2, outputs = { "rx" } }
local sd, se = mc:std("rx", 4)
print(string.format("MC at t = 4 s: std r_x = %.4f +- %.4f m (PCE %.4f)", sd, se, p:std("rx", 4)))

step("6. the tunnel, PCE against MC")
local file = dir .. "/tutorial_tunnel.svg"
uq.plot.tunnel { result = p, output = "rx", sigmas = { 1, 3 }, compare = mc, file = file }
seed.check_file(file, "<?xml")
print("written to " .. file .. " (and its data, .plot.csv)")
