-- moments.lua - Monte Carlo with store = "moments": the result keeps each
-- output's running moments instead of its samples. Its moments equal, bit
-- for bit, those of the same ensemble keeping its samples (a Lua function
-- of 10^4 samples, a series, a scenario whose samples fail, on 1 and 2
-- threads, one stopped by Ctrl-C); 10^6 runs of a Lua function stay under
-- 100 MB and their mean and variance match the closed form; sample queries
-- are refused by name; a save and load round trip is bit for bit.
local check = require "check"
local same, refused, moment_queries = check.same, check.refused, check.moment_queries
uq.quiet(true)

-- The moments queries of a and b (their kept-samples twin) agree bit for
-- bit, all but what tells the kinds of result apart.
local function same_moments(a, b, what)
  local qa, qb = moment_queries(a), moment_queries(b)
  assert(a.store == "moments" and b.store == "samples", what .. ": stores")
  assert(qa.tostring == qb.tostring .. '; moments only (store = "moments")',
         what .. ": " .. qa.tostring)
  qa.tostring, qb.tostring = nil, nil
  same(qa, qb, what)
end

-- a Lua function: 10^4 samples kept and streamed (40 blocks of 256) agree;
-- so do min and max with the samples' own
local f = function(a, b) return a + 2 * b + a * b end
local inputs = { uq.normal(1, 2, "a"), uq.uniform(0, 1, "b") }
local kept = uq.montecarlo(f, inputs, { samples = 10000, seed = 3 })
local streamed = uq.montecarlo(f, inputs, { samples = 10000, seed = 3, store = "moments" })
same_moments(streamed, kept, "function")
local y = kept:sample("y")
table.sort(y)
assert(streamed:min("y") == y[1] and streamed:max("y") == y[#y], "min and max")

-- a Latin hypercube, whose strata need every point at once: its points kept
same_moments(uq.montecarlo(f, inputs, { samples = 600, design = "lhs", store = "moments" }),
             uq.montecarlo(f, inputs, { samples = 600, design = "lhs" }), "lhs")

-- a series, on a Sobol' design whose size is no multiple of the block
local g = function(x) return { x, x * x, math.exp(x) } end
same_moments(uq.montecarlo(g, { uq.uniform(0, 1) }, { samples = 1001, design = "sobol", store = "moments" }),
             uq.montecarlo(g, { uq.uniform(0, 1) }, { samples = 1001, design = "sobol" }), "series")

-- a scenario whose samples fail (x > 0.8, about 21%): 600 samples on one and
-- two threads, their failures kept with their reasons
local flaky = check.flaky_scenario()
local skept = flaky:montecarlo { samples = 600, seed = 4, outputs = { "rx" }, threads = 1 }
assert(#skept:failures() > 60, "failed samples: " .. #skept:failures())
for _, threads in ipairs { 1, 2 } do
  same_moments(flaky:montecarlo { samples = 600, seed = 4, outputs = { "rx" }, threads = threads,
                                  store = "moments" }, skept, "scenario, threads " .. threads)
end

-- stopped by Ctrl-C (SIGINT from a background shell, as a terminal sends
-- it) in sample 700 of 2000, in a child mavuq (a second Ctrl-C would end
-- this one): the moments of the 699 samples done, saved, equal those the
-- same run keeping its samples holds
local mavuq = assert(arg[-1], "the program's path")
local dir = check.tempdir()
local function stopped_run(store)
  local path = dir .. "/cut_" .. store .. ".h5"
  local script = dir .. "/cut.lua"
  local w = assert(io.open(script, "w"))
  w:write(string.format([[
uq.quiet(true)
local calls, r = 0, nil
local function h(a, b)
  calls = calls + 1
  if calls == 700 then
    os.execute("(sleep 0.1; kill -INT $PPID) &")
    while true do end
  end
  return a + 2 * b + a * b
end
local ok, e = pcall(function()
  local x = { uq.normal(1, 2, "a"), uq.uniform(0, 1, "b") }
  r = uq.montecarlo(h, x, { samples = 2000, store = %q }) -- one line: the next one stops
  calls = -1
end)
assert(not ok and tostring(e):match("interrupted!$") and calls ~= -1, tostring(e))
r:save(%q)
]], store, path))
  w:close()
  assert(os.execute(string.format("%q %q 2>%q/cut.err", mavuq, script, dir)),
         check.read(dir .. "/cut.err"))
  assert(check.read(dir .. "/cut.err"):find("interrupted after 698 of 2000 samples", 1, true),
         "the note: " .. check.read(dir .. "/cut.err"))
  return uq.load(path)
end
local cut = stopped_run("moments")
assert(cut.status == "interrupted" and cut.done == 698, -- the first call: the nominal point
       "interrupted: " .. cut.status .. ", " .. cut.done .. " done")
same_moments(cut, stopped_run("samples"), "interrupted")

-- 10^6 runs: memory bounded (a state byte a sample; the points of an mc,
-- halton or sobol design are made a piece at a time and not kept), mean 2.5
-- and variance 49/3 - 6.25 of the closed form:
-- y = a (1 + b) + 2 b, E[a^2] = 5, E[(1 + b)^2] = 7/3, E[b + b^2] = 5/6
local function peak_mb()
  local status = check.read("/proc/self/status")
  return tonumber(status:match("VmHWM:%s*(%d+)")) / 1024
end
local big = uq.montecarlo(f, inputs, { samples = 1000000, seed = 5, store = "moments" })
local mean, se_mean = big:mean("y")
local var, se_var = big:var("y")
check.near(mean, 2.5, 4 * se_mean, "mean of 10^6")
check.near(var, 49 / 3 - 6.25, 4 * se_var, "variance of 10^6")
local peak = peak_mb()
print(string.format("10^6 runs: mean %.5f (SE %.5f), variance %.4f (SE %.4f); peak RSS %.1f MB",
                    mean, se_mean, var, se_var, peak))
-- the sanitizers' shadow memory and quarantine are theirs, not the program's
if not os.getenv("MAVUQ_SANITIZED") then
  assert(peak < 100, string.format("peak RSS %.1f MB", peak))
end

-- what needs the samples is refused, naming the query; a checkpoint too
local need = "expected a result that keeps its samples, got one that keeps moments only"
refused({ "quantile: ", need }, streamed.quantile, streamed, "y", 0.5)
refused({ "probability: ", need }, streamed.probability, streamed, "y", ">", 1)
refused({ "pdf: ", need }, streamed.pdf, streamed, "y")
refused({ "sample: ", need }, streamed.sample, streamed, "y")
refused({ "points: ", need }, streamed.points, streamed)
refused({ "write_samples: ", need }, streamed.write_samples, streamed, os.tmpname())
refused({ "enrich: ", need }, streamed.enrich, streamed, { samples = 10 })
refused({ "uq.plot.histogram: ", need }, uq.plot.histogram, { result = streamed, output = "y" })
refused({ "refit: ", need }, streamed.refit, streamed, { order = 1 })
refused({ "uq.montecarlo: store: \"moments\"", "expected no checkpoint" }, uq.montecarlo, f,
        inputs, { samples = 100, store = "moments", checkpoint = os.tmpname() })
refused({ "store: expected one of 'samples', 'moments', got 'moment'" }, uq.montecarlo, f,
        inputs, { samples = 100, store = "moment" })
refused({ "min: expected a Monte Carlo result" }, function()
  local p = uq.pce(f, inputs, { order = 2 })
  return p:min("y")
end)

-- saved and loaded: every query the same bits; the file holds the moments
-- (format version 2), not the samples
for k, r in ipairs { streamed, cut, flaky:montecarlo { samples = 300, seed = 4, outputs = { "rx" },
                                                        store = "moments" } } do
  local path = dir .. "/m" .. k .. ".h5"
  r:save(path)
  local back = uq.load(path)
  assert(back.store == "moments", "loaded store")
  same(moment_queries(back), moment_queries(r), "saved " .. k)
end
local p = assert(io.popen("h5dump -H " .. dir .. "/m1.h5"))
local layout = p:read("a")
p:close()
assert(layout:find('DATASET "moments"', 1, true) and not layout:find('DATASET "values"', 1, true),
       "h5dump lists /outputs/moments and no values")
p = assert(io.popen("h5dump -a /format_version " .. dir .. "/m1.h5"))
assert(p:read("a"):find("(0): 2", 1, true), "format version 2")
p:close()
os.execute("rm -rf " .. dir)
print("moments: ok")
