-- study_h5py_export.lua DIR - study files for study_h5py.py to read with
-- h5py, beside what mavuq says of them: a Monte Carlo of a scenario with
-- failed samples (mc.h5 at the default compression, mc6.h5 at level 6) and
-- its samples as r:write_samples writes them (mc.csv: states by name,
-- outputs), a sparse PCE by OMP and a kriging surrogate whose options hold
-- choices (omp.h5, kriging.h5); expected.txt lists the choices asked for,
-- "file object name value" a line, for the script to find by name.
local check = require "check"
uq.quiet(true)
local dir = assert(arg[1], "the directory to write into")

local mc = check.flaky_scenario():montecarlo { samples = 40, seed = 6, design = "lhs",
                                                outputs = { "rx", "rz" } }
assert(#mc:failures() > 0, "failed samples to save")
mc:save(dir .. "/mc.h5")
mc:save(dir .. "/mc6.h5", { compression = 6 })
mc:write_samples(dir .. "/mc.csv")

local function f(x, y) return { x + y * y, math.sin(x) * y } end
local inputs = { uq.normal(1, 0.5, "x"), uq.uniform(0, 2, "y") }
uq.pce(f, inputs, { method = "omp", transform = "uniform", series = "times", max_order = 3,
                    samples = 30, seed = 4, design = "sobol" }):save(dir .. "/omp.h5")
uq.pce(f, inputs, { method = "kriging", trend = "linear", kernel = "matern52",
                    fit_nugget = "on", samples = 20, seed = 5 }):save(dir .. "/kriging.h5")

local out = assert(io.open(dir .. "/expected.txt", "w"))
for _, line in ipairs {
  "mc / kind montecarlo", "mc / store samples", "mc /design name lhs",
  "omp / kind surrogate", "omp / store samples", "omp /design name sobol",
  "omp /surrogate method omp", "omp /surrogate/options transform uniform",
  "omp /surrogate/options series times",
  "kriging /surrogate method kriging", "kriging /surrogate/options trend linear",
  "kriging /surrogate/options kernel matern52", "kriging /surrogate/options fit_nugget on",
} do out:write(line, "\n") end
out:close()
print("study_h5py_export: files written to " .. dir)
