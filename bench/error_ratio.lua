-- error_ratio.lua - how a fit's reported error compares with its error on
-- new points, by repetition: the borehole function (tests/lua/borehole.lua)
-- from N LHS runs of seeds 1 .. reps, by each sparse selector and the
-- default method, its reported error (r:loo: the corrected leave-one-out
-- error, or the cross-validation where that is not reliable) over the
-- mean squared error on 10^4 Monte Carlo points, relative to their
-- variance. Prints per method and N the share of fits whose ratio lies
-- within a factor 3, and the ratio's median and range. Asserts nothing.
--
--   mavuq bench/error_ratio.lua [reps=100] [validation=10000]

package.path = (arg[0]:match("^(.*/)") or "./") .. "../tests/lua/?.lua;"
  .. (arg[0]:match("^(.*/)") or "./") .. "../scenarios/?.lua;" .. package.path
local seed = require "seed"
local borehole = require "borehole"
local reps = tonumber(seed.setting("reps", "100"))
local nval = tonumber(seed.setting("validation", "10000"))
io.stdout:setvbuf("line")

local validation = uq.montecarlo(borehole.f, borehole.inputs, { samples = nval, seed = 99 })
local points, y = validation:points(), validation:sample("y")
local mean, var = 0, 0
for i = 1, #y do mean = mean + y[i] / #y end
for i = 1, #y do var = var + (y[i] - mean)^2 end

-- The mean squared error of p at the validation points over their variance.
local function actual_error(p)
  local sum = 0
  for i = 1, #y do
    local e = p:eval(points[i]).y - y[i]
    sum = sum + e * e
  end
  return sum / var
end

print(string.format("borehole, %d validation points, %d seeds per case", nval, reps))
print(string.format("%-6s %4s  %8s  %8s  %8s  %8s  %s", "method", "N", "within3", "median",
                    "least", "most", "seconds"))
for _, n in ipairs { 100, 200 } do
  for _, method in ipairs { "lars", "omp", "ols", "auto" } do
    local ratios, within, t0 = {}, 0, uq.clock()
    for s = 1, reps do
      local p = uq.pce(borehole.f, borehole.inputs, { method = method, samples = n,
                                                      design = "lhs", seed = s })
      local ratio = p:loo("y") / actual_error(p)
      ratios[#ratios + 1] = ratio
      if ratio >= 1 / 3 and ratio <= 3 then within = within + 1 end
    end
    table.sort(ratios)
    print(string.format("%-6s %4d  %7.0f%%  %8.3g  %8.3g  %8.3g  %.0f", method, n,
                        100 * within / reps, ratios[(reps + 1) // 2], ratios[1], ratios[reps],
                        uq.clock() - t0))
  end
end
