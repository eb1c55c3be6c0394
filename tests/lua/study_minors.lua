-- study_minors.lua - study files of earlier format minors load as they
-- did: tests/data/study_minor2.h5 (a sparse PCE by OMP, its transform a
-- float code) and study_minor2_mc.h5 (a Monte Carlo with a failed sample,
-- states of int8), written by the build before format minor 3, answer
-- every query as the same studies made afresh (fixtures/study_minor2.lua)
-- do, bit for bit; saved again, they are files of this minor that load
-- with the same answers.
local check = require "check"
uq.quiet(true)
local studies = require "fixtures.study_minor2"
local data = assert(arg[0]:match("^(.*/)"), "the script's directory") .. "../data/"
local dir = check.tempdir()

local function compare(file, fresh, name)
  local old = uq.load(data .. file)
  check.same(check.queries(old, dir .. "/old_" .. name),
             check.queries(fresh, dir .. "/new_" .. name), name .. ": minor 2 against afresh")
  local again = uq.load(old:save(dir .. "/" .. name .. ".h5"))
  check.same(check.queries(again, dir .. "/again_" .. name),
             check.queries(fresh, dir .. "/fresh_" .. name), name .. ": saved again")
  return old
end

local omp = compare("study_minor2.h5", studies.surrogate(), "omp")
assert(omp.method == "omp", "the method: " .. tostring(omp.method))
local mc = compare("study_minor2_mc.h5", studies.montecarlo(), "mc")
assert(#mc:failures() == 1 and mc:failures()[1].reason:find("gave up at x", 1, true),
       "the failed sample and its reason")
-- the minor-3 file names its choices and states
local p = assert(io.popen("h5dump -d /surrogate/options/transform " .. dir .. "/omp.h5"))
assert(p:read("a"):find('"uniform"', 1, true), "the transform by name in the file saved again")
p:close()
p = assert(io.popen("h5dump -d /outputs/state " .. dir .. "/mc.h5"))
local states = p:read("a")
p:close()
assert(states:find('"failed"', 1, true) and states:find('"done"', 1, true), states)

os.execute("rm -rf " .. dir)
print("study_minors: files of format minor 2 load as the studies made afresh; all checks passed")
