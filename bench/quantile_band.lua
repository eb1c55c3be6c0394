-- quantile_band.lua - the cost of a quantile band over a whole record from
-- a PCE: 6 normal inputs, order 2 (28 terms), 1 301 output times (a 13 s
-- record at 100 Hz), the 0.05, 0.5 and 0.95 quantiles at every time from
-- 20 000 surrogate draws. Prints the median over 7 calls of one band call,
-- and the same band asked time by time (3 x 1 301 calls), with the ratio.
local inputs = {}
for i = 1, 6 do inputs[i] = uq.normal(0, 1, "x" .. i) end
local T = 1301
local function f(...)
  local x, y = { ... }, {}
  for k = 1, T do
    local s = 0
    for i = 1, 6 do s = s + math.sin(k / 200 + i) * x[i] + 0.1 * x[i] * x[i % 6 + 1] end
    y[k] = s
  end
  return y
end
local p = uq.pce(f, inputs, { order = 2 })
local q = { 0.05, 0.5, 0.95 }
local times = {}
local band
for r = 1, 7 do
  local t0 = uq.clock()
  band = p:quantile("y", q)
  times[r] = uq.clock() - t0
end
table.sort(times)
local t0 = uq.clock()
local worst = 0
for k = 1, T do
  for m = 1, 3 do
    local one = p:quantile("y", q[m], k, { bootstrap = 0, refine = 0 })
    worst = math.max(worst, math.abs(one - band[m][k]))
  end
end
local by_time = uq.clock() - t0
print(string.format("quantile band: %d terms, %d times, 3 quantiles, 20000 draws: "
                    .. "%.3f s (median of 7); time by time: %.2f s (%.0fx); largest difference %.2g",
                    p.nterms, T, times[4], by_time, by_time / times[4], worst))
