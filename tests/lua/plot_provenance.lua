-- plot_provenance.lua - every plot says what it shows, run with the real
-- gnuplot behind fixtures/kept_gnuplot, which keeps the script it was given
-- (gnuplot.gp) and the x range it drew (gnuplot.range) in the working
-- directory: the heading names each result's method, its runs and their
-- design, the legend its method; the x axis spans the data, no further;
-- compare's lines are drawn after the bands and wide; size sets a PNG's
-- pixels.

local check = require "check"
local read, refused = check.read, check.refused

uq.quiet(true)
-- a mission of 2 m at 0.8 m/s and a 3 s hover: 5.5 s, which gnuplot's
-- autoscale would widen to the tic at 6
local s = check.gust_scenario(0.8)
local p = s:pce { order = 2, samples = 20, outputs = { "rx" } }
local omp = p:refit { method = "omp" }
local small = s:pce { order = 1, samples = 10, outputs = { "rx" } }
local mc = s:montecarlo { samples = 40, outputs = { "rx" } }
local times = p:times()
local t0, t1 = times[1], times[#times]
assert(t0 == 0 and math.abs(t1 - 5.5) < 1e-9 and t1 % 1 ~= 0, "the mission ends off a tic")

-- what the last plot had gnuplot do: its script and the x range drawn
local function script() return read("gnuplot.gp") end
local function x_range()
  local lo, hi = read("gnuplot.range"):match("^(%S+)%s+(%S+)")
  return tonumber(lo), tonumber(hi)
end
local function spans(lo, hi, what)
  local a, b = x_range()
  local tol = 1e-9 * (1 + math.abs(hi - lo))
  assert(math.abs(a - lo) <= tol and math.abs(b - hi) <= tol,
         string.format("%s: x drawn over [%g, %g], the data over [%g, %g]", what, a, b, lo, hi))
end
-- the script's title and the SVG both hold every text of want
local function says(file, want)
  local gp, svg = script(), read(file)
  local title = gp:match("\nset title ([^\n]*)") or gp:match("\nset multiplot[^\n]* title ([^\n]*)")
  for _, w in ipairs(want) do
    assert(svg:find(w, 1, true), string.format("%s lacks %q", file, w))
  end
  assert(title and title:find((want[1]:gsub("'", "''")), 1, true), -- a gnuplot string
         string.format("the title %q lacks %q", tostring(title), want[1]))
end
-- the plot command's elements, in the order drawn
local function elements()
  local plot = script():match("\nplot (.-)\n[^ ]") or error("no plot command")
  local list = {}
  for e in (plot .. ", \\\n  "):gmatch("(.-), \\\n  ") do list[#list + 1] = e end
  return list
end

-- a tunnel of an omp result against Monte Carlo: both named by method, runs
-- and design; Monte Carlo's lines after every band, and wide
uq.plot.tunnel { result = omp, output = "rx", compare = mc, file = "omp.svg" }
says("omp.svg", { "omp (PCE), 20 LHS runs vs Monte Carlo, 40 random runs", "omp mean",
                  "omp ±1σ", "omp ±3σ", "Monte Carlo mean", "Monte Carlo ±1σ",
                  "Monte Carlo ±3σ" })
spans(t0, t1, "tunnel")
local last_band, first_compare = 0, math.huge
for i, e in ipairs(elements()) do
  if e:find("filledcurves", 1, true) then last_band = i end
  if e:find("#d62728", 1, true) then
    first_compare = math.min(first_compare, i)
    assert(tonumber(e:match(" lw ([%d.]+)")) >= 2.5, "a thin Monte Carlo line: " .. e)
  end
end
assert(last_band > 0 and first_compare < math.huge and first_compare > last_band,
       "Monte Carlo's lines are drawn before a band: " .. script())

-- the default method of refit, and the same method compared: "compare"
uq.plot.tunnel { result = p:refit {}, output = "rx", compare = mc, file = "auto.svg",
                 title = "my title" }
says("auto.svg", { "auto (PCE), 20 LHS runs vs Monte Carlo, 40 random runs", "my title",
                   "auto mean" })
uq.plot.tunnel { result = p, output = "rx", compare = small, sigmas = { 2 }, file = "same.svg" }
says("same.svg", { "pce_regression (PCE), 20 LHS runs vs compare: pce_regression (PCE), " ..
                   "10 LHS runs", "pce_regression ±2σ", "compare ±2σ" })
spans(t0, t1, "tunnel of two PCEs")

-- quantiles, Monte Carlo alone, of a Sobol' design
local qmc = s:montecarlo { samples = 16, design = "sobol", outputs = { "rx" } }
uq.plot.tunnel { result = qmc, output = "rx", quantiles = { 0.1, 0.5, 0.9 }, file = "q.svg" }
says("q.svg", { "Monte Carlo, 16 Sobol' runs", "Monte Carlo 0.1..0.9", "Monte Carlo q0.5" })
spans(t0, t1, "quantile tunnel")

-- failed runs: the done ones of all
local flaky = check.flaky_scenario():montecarlo { samples = 40, outputs = { "rx" } }
local done = flaky:points() -- those of x <= 0.8
for _, x in ipairs(done) do assert(x[1] <= 0.8, "a run of x > 0.8 done") end
assert(#done < 40 and #done + #flaky:failures() == 40, #done .. " runs done")
uq.plot.tunnel { result = flaky, output = "rx", file = "flaky.svg" }
says("flaky.svg", { string.format("Monte Carlo, %d of 40 random runs", #done) })
spans(0, 0.2, "tunnel of a short flight")

-- series: moments and Sobol indices
uq.plot.moments { result = mc, outputs = { "rx" }, file = "moments.svg" }
says("moments.svg", { "Monte Carlo, 40 random runs", "mean and standard deviation" })
spans(t0, t1, "moments")
uq.plot.sobol { result = omp, output = "rx", file = "sobol.svg" }
says("sobol.svg", { "omp (PCE), 20 LHS runs", "first-order Sobol indices" })
spans(t0, t1, "sobol")

-- densities: the histogram over the samples' range, the pdf over its points
local at = mc:sample("rx", 3)
local lo, hi = math.huge, -math.huge
for _, v in ipairs(at) do lo, hi = math.min(lo, v), math.max(hi, v) end
uq.plot.histogram { result = mc, output = "rx", t = 3, file = "hist.svg" }
says("hist.svg", { "Monte Carlo, 40 random runs", "histogram of 40 samples",
                   "Monte Carlo samples" })
spans(lo, hi, "histogram")
uq.plot.histogram { result = omp, output = "rmse_x", file = "hist_omp.svg" }
says("hist_omp.svg", { "omp (PCE), 20 LHS runs", "histogram of 20000 surrogate draws",
                       "omp surrogate draws" })
local pdf = omp:pdf("rx", 3)
uq.plot.pdf { result = omp, output = "rx", t = 3, compare = mc, file = "pdf.svg" }
says("pdf.svg", { "omp (PCE), 20 LHS runs vs Monte Carlo, 40 random runs", "kernel density" })
spans(pdf.x[1], pdf.x[#pdf.x], "pdf")

-- size: the PNG's width and height (its IHDR chunk, big-endian at byte 17)
uq.plot.tunnel { result = omp, output = "rx", compare = mc, file = "small.png",
                 size = { 800, 500 } }
local png = read("small.png")
assert(png:sub(1, 8) == "\137PNG\r\n\26\n", "not a PNG")
local w, h = string.unpack(">I4I4", png, 17)
assert(w == 800 and h == 500, string.format("small.png is %d x %d", w, h))
uq.plot.tunnel { result = omp, output = "rx", file = "default.png" }
w, h = string.unpack(">I4I4", read("default.png"), 17)
assert(w == 1000 and h == 600, string.format("default.png is %d x %d", w, h))
local T = uq.plot.tunnel
refused({ "uq.plot.tunnel: size: expected { width, height } in pixels, got 1 number" }, T,
        { result = mc, output = "rx", file = "x.png", size = { 800 } })
refused({ "uq.plot.tunnel: option 'size[2]': expected a number in [100, 10000], got 50" }, T,
        { result = mc, output = "rx", file = "x.png", size = { 800, 50 } })
refused({ "uq.plot.tunnel: size: expected a plot file to size (file = ...), got none" }, T,
        { result = mc, output = "rx", size = { 800, 500 } })
print("plot_provenance: every plot names its results and spans its data")
