-- paper_fig4.lua - the seed's Fig. 4: the standard-deviation tunnel of r_x
-- (mean +- 1 sigma and +- 3 sigma over time) at phi_max = 30 deg for
-- v in {0.5, 1, 2} m/s, from a PCE of 300 Latin-hypercube runs (order 3)
-- and from 1000 Monte Carlo runs, drawn together (SVG and PNG) with their
-- CSV, and beside it the tunnel of a sparse PCE of the same runs by the
-- default method auto, which chooses its polynomials, q-norm, selector,
-- degree and terms by cross-validation (mavuq(7), SURROGATE METHODS). Prints the largest PCE-vs-MC difference of
-- the mean and of the std in units of Monte Carlo's standard error, over
-- the whole mission and where the PCE's leave-one-out error is below 0.02,
-- and for both PCEs the share of the output times at which their mean and
-- std are within 3 standard errors of Monte Carlo's, with each fit check's
-- caution (r.warning: the times whose moments depart from their samples')
-- beside the comparison it explains. The sparse tunnel at the fastest speed
-- is also drawn at 800 x 500 as DIR/tunnel.png, the README's figure
-- (docs/tunnel.png is a copy of results/tunnel.png).
--
--   mavuq scenarios/paper_fig4.lua [quick] [variant=seed] [out=DIR]
--
-- It also compares the tunnels across speeds over the time all missions
-- share (the shortest mission), where the seed reports that they widen.
-- Checks: stds are non-negative, zero at the start (the start is certain)
-- and positive later, and PCE agrees with MC within 4 standard errors
-- where its LOO error is below 0.02. "quick" flies v = 0.5 and 2 with 40
-- PCE runs (order 2) and 200 Monte Carlo runs (100 under the sanitizers);
-- ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local variant = seed.setting("variant", "corrected")
local dir = seed.out_dir()
local speeds, pce_runs, order, mc_runs = { 0.5, 1, 2 }, 300, 3, 1000
if quick then
  speeds, pce_runs, order, mc_runs = { 0.5, 2 }, 40, 2, seed.sanitized and 100 or 200
end

local shared_end = 5 / speeds[#speeds] + 3 -- the fastest mission (5 m of path) lasts this long
local early = {}
print(string.format("Fig. 4: r_x tunnels at phi_max = 30 deg, PCE order %d on %d LHS runs, "
                    .. "MC on %d runs", order, pce_runs, mc_runs))
for _, v in ipairs(speeds) do
  local s = seed.scenario(v, 30, variant)
  local p = s:pce { order = order, samples = pce_runs, seed = 1, outputs = { "rx" } }
  local cautions = { { "PCE", p.warning } }
  local mc = s:montecarlo { samples = mc_runs, seed = 2, outputs = { "rx" } }
  local pm, ps, loo = p:mean("rx"), p:std("rx"), p:loo("rx")
  local mm, mse = mc:mean("rx")
  local ms, sse = mc:std("rx")
  local dm, ds, dm_ok, ds_ok, held, top, sum, n = 0, 0, 0, 0, 0, 0, 0, 0
  local times = p:times()
  seed.check(ps[1] == 0 and ms[1] == 0, "the start is certain: std 0 at t = 0")
  for k = 2, #pm do
    local zm, zs = math.abs(pm[k] - mm[k]) / mse[k], math.abs(ps[k] - ms[k]) / sse[k]
    dm, ds = math.max(dm, zm), math.max(ds, zs)
    if loo[k] < 0.02 then dm_ok, ds_ok, held = math.max(dm_ok, zm), math.max(ds_ok, zs), held + 1 end
    seed.check(ps[k] >= 0 and ms[k] >= 0, "a negative std at sample " .. k)
    top = math.max(top, ms[k])
    if times[k] <= shared_end then sum, n = sum + ms[k], n + 1 end
  end
  seed.check(top > 0, "the gust leaves r_x certain")
  seed.check(dm_ok <= 4 and ds_ok <= 4, string.format("PCE and MC differ by %.2f / %.2f SE where "
                                                      .. "LOO < 0.02", dm_ok, ds_ok))
  early[#early + 1] = sum / n
  local sparse = p:refit {} -- the default method, auto
  cautions[2] = { "sparse PCE", sparse.warning }
  local name = string.format("%s/paper_fig4_v%g", dir, v)
  for _, ext in ipairs { ".svg", ".png" } do
    uq.plot.tunnel { result = p, output = "rx", sigmas = { 1, 3 }, compare = mc, file = name .. ext,
                     csv = name .. ".csv",
                     title = string.format("r_x tunnel, v = %g m/s, phi_max = 30 deg", v) }
    uq.plot.tunnel { result = sparse, output = "rx", sigmas = { 1, 3 }, compare = mc,
                     file = name .. "_sparse" .. ext, csv = name .. "_sparse.csv",
                     title = string.format("r_x tunnel, sparse PCE, v = %g m/s, phi_max = 30 deg",
                                           v) }
  end
  if v == speeds[#speeds] then -- the README's figure, small
    uq.plot.tunnel { result = sparse, output = "rx", sigmas = { 1, 3 }, compare = mc,
                     file = dir .. "/tunnel.png", csv = dir .. "/tunnel.csv", size = { 800, 500 },
                     title = string.format("r_x of a quadrotor in a random gust, v = %g m/s", v) }
    seed.check_file(dir .. "/tunnel.png")
  end
  print(string.format("  v = %-3g  max |mean diff| %6.2f SE, max |std diff| %6.2f SE; where LOO "
                      .. "< 0.02 (%d of %d times): %5.2f SE and %5.2f SE; largest std %.4f m",
                      v, dm, ds, held, #pm - 1, dm_ok, ds_ok, top))
  print(string.format("    within 3 SE of MC at both mean and std: PCE order %d %5.1f%% of the times, "
                      .. "sparse PCE (auto) %5.1f%%", order, 100 * seed.share_within(p, mc, "rx"),
                      100 * seed.share_within(sparse, mc, "rx")))
  for _, c in ipairs(cautions) do
    if c[2] then print(string.format("    %s fit check: %s", c[1], c[2])) end
  end
  seed.check_file(name .. ".svg", "<?xml")
  seed.check_file(name .. ".png")
  seed.check_file(name .. "_sparse.svg", "<?xml")
  seed.check(seed.check_file(name .. ".csv", "t,rx_mean,rx_std") == #pm + 1, "one line per time")
  print("    " .. name .. ".svg, .png, .csv")
end
local parts = {}
for k, v in ipairs(speeds) do parts[k] = string.format("%.4f m at v = %g", early[k], v) end
print(string.format("mean MC std of r_x over the first %.1f s: %s", shared_end,
                    table.concat(parts, ", ")))
