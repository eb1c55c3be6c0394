-- sensitivity.lua - what the seed did not show: which germ of the gust
-- (Eq. 27, corrected: xi1..3 the amplitudes, xi4..6 the frequencies of the
-- x, y, z force) drives the variance of the position and of the commands,
-- and when. Sobol indices over time from a PCE of order 3 on 300 LHS runs
-- of the seed's mission at v = 1 m/s, phi_max = 30 deg: one stacked plot
-- (SVG and PNG) and CSV per signal, and a summary of the dominant germ.
--
--   mavuq scenarios/sensitivity.lua [quick] [out=DIR]
--
-- "quick" uses order 2 on 40 runs, r_x and F only, and checks that the
-- indices are consistent (0 <= S <= ST <= 1, sum S <= 1); ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local dir = seed.out_dir()
local order, runs = 3, 300
local signals = { "rx", "ry", "rz", "thrust_cmd", "phi_cmd" }
if quick then order, runs, signals = 2, 40, { "rx", "thrust_cmd" } end

local s = seed.scenario(1, 30)
local p = s:pce { order = order, samples = runs, seed = 1, outputs = signals }
local names = {}
for k, i in ipairs(s:inputs()) do names[k] = i.name end
local times = p:times()
print(string.format("Sobol indices over time, PCE order %d on %d LHS runs (v = 1 m/s, "
                    .. "phi_max = 30 deg)", order, runs))
for _, sig in ipairs(signals) do
  local S = p:sobol(sig)
  -- consistency at every time where the signal varies
  local var = p:var(sig)
  for k = 1, #times do
    if var[k] > 1e-14 then
      local sum = 0
      for _, n in ipairs(names) do
        local f, t = S.first[n][k], S.total[n][k]
        seed.check(f >= -1e-9 and f <= t + 1e-9 and t <= 1 + 1e-9,
                   string.format("%s at t = %g: S = %g, ST = %g for %s", sig, times[k], f, t, n))
        sum = sum + f
      end
      seed.check(sum <= 1 + 1e-9, string.format("%s at t = %g: sum S = %g", sig, times[k], sum))
    end
  end
  -- which germ has the largest first-order index, at a few times
  local line = {}
  for _, t in ipairs { 1, 2, 4, 6, times[#times] } do
    local k = math.floor(t * (#times - 1) / times[#times] + 0.5) + 1
    local best, bv = "-", -1
    for _, n in ipairs(names) do
      if S.first[n][k] > bv then best, bv = n, S.first[n][k] end
    end
    line[#line + 1] = string.format("t=%g s: %s (%.2f)", times[k], best, bv)
  end
  print(string.format("  %-10s %s", sig, table.concat(line, ", ")))
  local file = string.format("%s/sensitivity_%s.svg", dir, sig)
  for _, f in ipairs { file, (file:gsub("%.svg$", ".png")) } do
    uq.plot.sobol { result = p, output = sig, index = "first", file = f,
                    title = "first-order Sobol indices of " .. sig }
  end
  seed.check_file(file, "<?xml")
  seed.check(seed.check_file(file:gsub("%.svg$", ".plot.csv"), "t," .. names[1]) == #times + 1,
             "one line per time")
  print("    " .. file .. " and .plot.csv")
end
