-- study_file.lua - results saved with r:save and loaded with uq.load: every
-- query of the loaded result returns the same numbers, bit for bit (moments
-- with their standard errors, quantiles with intervals, probabilities,
-- densities, samples, Sobol indices with groups, validation errors,
-- evaluations, coefficients, the CSV exports byte for byte), for Monte
-- Carlo with failed samples and one without random inputs, a PCE by
-- regression and by projection, a sparse PCE, a PCE of correlated,
-- empirical and tabulated inputs, and a fit to data; values kept to 16 bits
-- are within half their last bit, the file smaller. h5dump (from the set-up's hdf5-tools) lists the datasets
-- mavuq(7) documents. A truncated file, a flipped byte in the outputs, a
-- file that is not HDF5, a missing one, a directory and a FIFO (at once) are
-- refused with a message.
local check = require "check"
local refused = check.refused
uq.quiet(true)
local dir = check.tempdir()

local same, queries = check.same, check.queries

local saved = 0
local function round_trip(r, name)
  local path = dir .. "/" .. name .. ".h5"
  assert(r:save(path) == path, "save returns its path")
  local back = uq.load(path)
  same(queries(r, dir .. "/a_" .. name), queries(back, dir .. "/b_" .. name), name)
  saved = saved + 1
  return path, back
end

-- ---- Monte Carlo of a scenario, with failed samples -------------------------
local s = check.flaky_scenario()
local mc = s:montecarlo { samples = 60, seed = 2, outputs = { "rx", "rz" } }
assert(#mc:failures() > 3, "failed samples to save")
local mc_path, mc_back = round_trip(mc, "mc")
assert(mc_back.description == tostring(s), "the description: " .. tostring(mc_back.description))
refused({ "enrich", "no design to continue" }, mc_back.enrich, mc_back, { samples = 2 })

-- ---- a model's reasons with control characters and bytes that are not UTF-8 --
-- A failure's reason is a model's text: kept as text a terminal shows (each
-- control character but tab and newline, and each invalid byte, a '?'), so
-- that the file r:save writes is one uq.load takes.
local rude = uq.disturbance.define {
  name = "rude", params = { { name = "x", default = 0 } },
  force = function(t, state, p)
    if p.x > 0.5 and t > 0.05 then error("bad\r\27[1m\255 x\tat\n" .. p.x, 0) end
    return 0, 0, 0
  end }
local q = uq.plant.quadrotor { position = { 0, 0, 10 } }
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
local rude_mc = uq.scenario { plant = q, duration = 0.1,
                              controller = uq.controller.openloop { speed = { w, w, w, w } },
                              disturbance = rude { x = uq.normal(0, 1, "x") } }:montecarlo {
  samples = 20, seed = 3, outputs = { "rz" } }
local failures = rude_mc:failures()
assert(#failures > 0, "failed samples of the rude disturbance")
for _, f in ipairs(failures) do
  assert(f.reason:find("bad??[1m? x\tat\n", 1, true), "a reason made text: " .. f.reason)
end
round_trip(rude_mc, "rude_reasons")

-- ---- no random input at all: designs of 0 columns ----------------------------
round_trip(uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
                         duration = 0.02 }:montecarlo { samples = 3, outputs = { "rz" } },
           "no_inputs")

-- ---- surrogates of a scenario -------------------------------------------------
local gust = uq.scenario {
  plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05, "ax"),
                                                         uq.uniform(0.1, 0.3, "ay"), 0.2 } },
  waypoints = { { 0, 0, 0 }, { 0.2, 0, 0.1 } }, speed = 1 }
round_trip(gust:pce { order = 2, samples = 30, outputs = { "rx", "ry" } }, "regression")
round_trip(gust:pce { order = 2, design = "tensor", outputs = { "rx" } }, "projection")
round_trip(gust:surrogate { method = "lars", max_order = 3, samples = 40, outputs = { "ry" } },
           "lars")
-- the default method keeps its choice (sets, picks, terms) in the file: loaded, not refitted
local auto_path = round_trip(gust:surrogate { samples = 40, outputs = { "rx", "ry" } }, "auto")

-- ---- inputs of every kind a file keeps ----------------------------------------
local a, b = uq.correlate({ uq.normal(1, 2, "a"), uq.beta(2, 3, 0, 1, "b") },
                          { { 1, 0.4 }, { 0.4, 1 } })
local e = uq.empirical({ 1, 2, 2, 3, 5, 8 }, "e")
local t = uq.distribution { quantile = function(u) return u * u end, points = 50, name = "t" }
local f = function(x, y, z, v) return { x + y * z, x * y + v } end
local fpath = round_trip(uq.pce(f, { a, b, e, t }, { order = 2, samples = 60 }), "inputs")
local rows, ys = {}, {}
for i = 1, 20 do
  rows[i] = { a = 0.1 * i, b = i / 21, e = ({ 1, 2, 3, 5, 8 })[i % 5 + 1], t = (i / 21) ^ 2 }
  ys[i] = f(rows[i].a, rows[i].b, rows[i].e, rows[i].t)[1]
end
round_trip(uq.fit { inputs = { a, b, e, t }, x = rows, y = ys, order = 1 }, "data")

-- ---- the layout h5dump shows ----------------------------------------------------
local p = assert(io.popen("h5dump -n 1 " .. fpath))
local listing = p:read("a")
p:close()
for _, object in ipairs { "/design/points", "/inputs/names", "/inputs/kinds", "/inputs/parameters",
                          "/inputs/correlation", "/inputs/table3", "/inputs/table4",
                          "/outputs/times", "/outputs/series", "/outputs/series_units",
                          "/outputs/scalars", "/outputs/scalar_units", "/outputs/values",
                          "/outputs/state", "/outputs/reasons", "/surrogate/options/order",
                          "/surrogate/state", "/surrogate/expansion/offsets",
                          "/surrogate/expansion/degrees", "/surrogate/expansion/coefficients" } do
  assert(listing:find(" " .. object .. "\n", 1, true), "h5dump does not list " .. object)
end
p = assert(io.popen("h5dump -n 1 " .. auto_path))
assert(p:read("a"):find(" /surrogate/state\n", 1, true), "auto saves its fit's state")
p:close()
p = assert(io.popen("h5dump -a /format_version " .. fpath))
assert(p:read("a"):find("(0): 1", 1, true), "h5dump reads format_version 1")
p:close()

-- ---- damaged files ------------------------------------------------------------------
-- at compression 0 the values are in the file as they are: one of them is found and flipped
local plain_path = mc:save(dir .. "/plain.h5", { compression = 0 })
local bytes = check.read(plain_path)
local function write(path, text)
  local out = assert(io.open(path, "wb"))
  out:write(text)
  out:close()
  return path
end
refused({ "uq.load", "damaged" }, uq.load, write(dir .. "/half.h5", bytes:sub(1, #bytes // 2)))
-- a byte of the outputs flipped: the first done sample's rz at t = 0 is 10
local at = bytes:find(string.pack("<d", mc:sample("rz", 0)[1]), 1, true)
assert(at, "the outputs' bytes in the file")
local flipped = bytes:sub(1, at + 2) .. string.char(bytes:byte(at + 3) ~ 0x10) .. bytes:sub(at + 4)
refused({ "uq.load", "damaged" }, uq.load, write(dir .. "/flipped.h5", flipped))
refused({ "uq.load", "expected a study file (HDF5)" }, uq.load, write(dir .. "/text.h5", "sample,x\n"))
refused({ "uq.load", "cannot be read" }, uq.load, dir .. "/none.h5")
refused({ "save", "expected a regular file" }, mc.save, mc, "/dev/null")
refused({ "save: no option 'bogus' (options: description, compression, precision)" }, mc.save, mc,
        dir .. "/x.h5", { bogus = 1 })
refused({ "save: option 'compression': expected an integer in [0, 9], got 10" }, mc.save, mc,
        dir .. "/x.h5", { compression = 10 })
refused({ "save: option 'compression'", "got 1.5" }, mc.save, mc, dir .. "/x.h5",
        { compression = 1.5 })
refused({ "save: option 'compression'", "got string" }, mc.save, mc, dir .. "/x.h5",
        { compression = "high" })
refused({ "save: option 'precision': expected an integer in [1, 52], got 0" }, mc.save, mc,
        dir .. "/x.h5", { precision = 0 })

-- ---- values kept to fewer bits: within half the last kept bit, said by the file ------
local whole, rounded = uq.load(mc:save(dir .. "/whole.h5")),
                       uq.load(mc:save(dir .. "/rounded.h5", { precision = 16 }))
assert(mc.precision == nil and whole.precision == 52 and rounded.precision == 16,
       "precision: " .. tostring(whole.precision) .. ", " .. tostring(rounded.precision))
assert(#check.read(dir .. "/rounded.h5") < #check.read(dir .. "/whole.h5"), "a smaller file")
-- saved again, it says the bits its values kept, whatever is asked above them
assert(uq.load(rounded:save(dir .. "/again.h5")).precision == 16, "saved again: 16 bits")
assert(uq.load(rounded:save(dir .. "/again.h5", { precision = 8 })).precision == 8, "8 bits")
for _, t in ipairs(mc:times()) do
  local a, b = mc:sample("rz", t), rounded:sample("rz", t)
  for i = 1, #a do
    assert(math.abs(b[i] - a[i]) <= 2^-17 * math.abs(a[i]),
           string.format("rz at %g, sample %d: %.17g kept as %.17g", t, i, a[i], b[i]))
  end
end

-- ---- what is not a regular file is refused before it is opened ------------------
-- A FIFO without a writer would block an open for reading: each refusal
-- must come at once. A writer that opens it after 3 s (and gives up at 8)
-- turns a regression into a slow answer that fails, not a hang.
local fifo = dir .. "/pipe.h5"
assert(os.execute("mkfifo " .. fifo), "mkfifo")
os.execute("(timeout 8 sh -c 'sleep 3; : > " .. fifo .. "') >/dev/null 2>&1 &")
for _, case in ipairs {
  { "uq.load", function() return uq.load(fifo) end, "got a FIFO" },
  { "uq.empirical", function() return uq.empirical { file = fifo, column = "x" } end,
    "got '" .. fifo .. "', a FIFO" },
} do
  local t0 = uq.clock()
  refused({ case[1], "a regular file", case[3] }, case[2])
  local took = uq.clock() - t0
  assert(took < 1, string.format("%s on a FIFO took %.2f s", case[1], took))
end
refused({ "uq.load", "expected a study file (a regular file), got a directory" }, uq.load, dir)

os.execute("rm -rf " .. dir)
print(string.format("study_file: %d results saved and loaded, every query identical; all checks "
                    .. "passed", saved))
