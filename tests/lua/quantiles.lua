-- quantiles.lua - quantiles over time: r:quantile on a series gives the
-- band over every time at once, for one q or an array of them; from a PCE
-- of a linear model they are the normal quantiles mu + sigma z_q within
-- their standard errors; a band equals the quantiles asked time by time;
-- Monte Carlo gives order-statistic intervals that hold the true quantile;
-- uq.plot.tunnel{ quantiles = } draws and exports the same band.
local check = require "check"
local refused = check.refused
uq.quiet(true)

-- y(t_k) = 2 + 3 (k / T) a, a standard normal: at time k its q-quantile is
-- 2 + 3 (k / T) z_q, and a PCE of order 1 is exact
local T = 50
local function f(a)
  local y = {}
  for k = 1, T do y[k] = 2 + 3 * (k / T) * a end
  return y
end
local a = uq.normal(0, 1, "a")
local p = uq.pce(f, { a }, { order = 1 })
local z = { [0.05] = -1.6448536269514722, [0.5] = 0, [0.95] = 1.6448536269514722,
            [0.001] = -3.090232306167814 }
local density = function(x) return math.exp(-x * x / 2) / math.sqrt(2 * math.pi) end

local draws = 200000
local band = p:quantile("y", { 0.05, 0.5, 0.95 }, { draws = draws })
assert(#band == 3 and #band[1] == T, "one array over time per q")
for m, q in ipairs { 0.05, 0.5, 0.95 } do
  for k = 1, T, 7 do
    local sigma = 3 * k / T
    local se = sigma * math.sqrt(q * (1 - q) / draws) / density(z[q])
    check.near(band[m][k], 2 + sigma * z[q], 5 * se, string.format("q %g at k %d", q, k))
  end
end
-- the default draws grow for a quantile far in the tail: 100 beyond it
local tail = p:quantile("y", 0.001, T)
local se = 3 * math.sqrt(0.001 * 0.999 / 100000) / density(z[0.001])
check.near(tail, 2 + 3 * z[0.001], 5 * se, "q 0.001 from the default draws")

-- a band is the quantiles asked time by time (the same draws; the
-- quantile at a time without its interval: 200 refits at each of the 50
-- were most of the test's time under the sanitizers)
local one = p:quantile("y", 0.95)
for k = 1, T do
  check.near(one[k], p:quantile("y", 0.95, k, { bootstrap = 0 }), 1e-12, "band against time " .. k)
end
-- a scalar with an array of q: an array of numbers
local s = uq.pce(function(x) return 2 + 3 * x end, { a }, { order = 1 })
local qs = s:quantile("y", { 0.05, 0.95 })
assert(type(qs[1]) == "number" and #qs == 2 and qs[1] < qs[2], "scalar: numbers")

-- Monte Carlo: the value and its order-statistic interval hold the quantile
local mc = uq.montecarlo(f, { a }, { samples = 4000 })
local v, lo, hi = mc:quantile("y", 0.95, T, { ci = 0.999 })
assert(lo <= v and v <= hi, "the interval holds the estimate")
assert(lo <= 2 + 3 * z[0.95] and 2 + 3 * z[0.95] <= hi,
       string.format("[%g, %g] holds the true quantile %g", lo, hi, 2 + 3 * z[0.95]))
local vs, los, his = mc:quantile("y", 0.5)
assert(#vs == T and #los == T and #his == T and los[T] <= vs[T] and vs[T] <= his[T],
       "arrays over time")

-- refusals
refused({ "quantile", "draws", "got 0" }, p.quantile, p, "y", 0.5, 1, { draws = 0 })
refused({ "quantile", "ci", "got 1.5" }, mc.quantile, mc, "y", 0.5, 1, { ci = 1.5 })
refused({ "quantile", "no option 'drawz'" }, p.quantile, p, "y", 0.5, 1, { drawz = 5 })
refused({ "quantile", "q", "got 2" }, p.quantile, p, "y", { 0.5, 2 }, 1)
refused({ "quantile", "q[2]", "got string" }, p.quantile, p, "y", { 0.5, "x" }, 1)

-- uq.plot.tunnel draws the same band, and its CSV holds it
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir " .. dir))
local file, csv = uq.plot.tunnel { result = p, output = "y", quantiles = { 0.95, 0.05, 0.5 },
                                   file = dir .. "/band.svg" }
local lines = {}
for line in io.lines(csv) do lines[#lines + 1] = line end
assert(lines[1] == "t,y_mean,y_q0.05,y_q0.5,y_q0.95", lines[1])
local default = p:quantile("y", { 0.05, 0.5, 0.95 })
local row = {}
for v in lines[1 + T]:gmatch("[^,]+") do row[#row + 1] = tonumber(v) end
for m = 1, 3 do check.near(row[2 + m], default[m][T], 1e-12, "the CSV's band") end
refused({ "uq.plot.tunnel", "sigmas and quantiles" }, uq.plot.tunnel,
        { result = p, output = "y", quantiles = { 0.05 }, sigmas = { 1 } })
os.remove(file)
os.remove(csv)
os.remove(dir)
print("quantiles: all checks passed")
