-- density.lua - kernel density estimates against an independent fact: the
-- Gaussian-kernel estimate of standard normal samples has the expectation
-- of the N(0, 1 + h^2) density (the normal convolved with the kernel), so
-- at 100 000 samples it lies within a few standard errors of it,
-- sqrt(f R(K) / (n h)) with R(K) = 1 / (2 sqrt(pi)).
local check = require "check"
local refused = check.refused
local n = 100000
local mc = uq.montecarlo(function(a) return { a, 2 * a } end, { uq.normal(0, 1, "a") },
                         { samples = n })
local at = { -1.5, 0, 0.7, 2 }
local d = mc:pdf("y", 1, { at = at })
local h = d.bandwidth
-- Silverman's rule: 0.9 min(s, IQR / 1.34) n^(-1/5), for a normal sample about 0.9 n^(-1/5)
check.near(h, 0.9 * n ^ -0.2, 0.02 * h, "Silverman's bandwidth")
for j, x in ipairs(at) do
  local want = math.exp(-x * x / (2 * (1 + h * h))) / math.sqrt(2 * math.pi * (1 + h * h))
  local se = math.sqrt(want / (2 * math.sqrt(math.pi)) / (n * h))
  check.near(d.density[j], want, 4 * se, "density at " .. x)
end
-- the default grid: 200 points over the range widened by 3 h; it integrates to 1
local g = mc:pdf("y", 2)
assert(#g.x == 200 and #g.density == 200, "200 points")
local area = 0
for j = 2, #g.x do area = area + (g.x[j] - g.x[j - 1]) * (g.density[j] + g.density[j - 1]) / 2 end
check.near(area, 1, 1e-3, "the estimate integrates to 1")
local wide = mc:pdf("y", 1, { bandwidth = 0.5, points = 11 })
assert(wide.bandwidth == 0.5 and #wide.x == 11, "a bandwidth and points given")
-- a surrogate's: from its draws
local p = uq.pce(function(a) return 3 + a end, { uq.normal(0, 1, "a") }, { order = 1 })
local pd = p:pdf("y", { at = { 3 } })
check.near(pd.density[1], 1 / math.sqrt(2 * math.pi * (1 + pd.bandwidth ^ 2)), 0.02,
           "a PCE's density at its mean")
-- uq.plot.pdf draws it and keeps the same numbers
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir " .. dir))
local file, csv = uq.plot.pdf { result = mc, output = "y", t = 1, compare = p,
                                file = dir .. "/pdf.svg" }
local lines = {}
for line in io.lines(csv) do lines[#lines + 1] = line end
assert(lines[1] == "y,density,compare_density" and #lines == 201, lines[1])
refused({ "pdf", "'y' is a series: give a time t" }, mc.pdf, mc, "y")
refused({ "pdf", "bandwidth", "got -1" }, mc.pdf, mc, "y", 1, { bandwidth = -1 })
refused({ "pdf", "no option 'bins'" }, mc.pdf, mc, "y", 1, { bins = 3 })
refused({ "uq.plot.pdf", "t", "expected a time t" }, uq.plot.pdf, { result = mc, output = "y" })
os.remove(file)
os.remove(csv)
os.remove(dir)
print(string.format("density: bandwidth %.4f; all checks passed", h))
