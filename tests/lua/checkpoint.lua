-- checkpoint.lua - ensembles that survive their process (checkpoint =
-- "run.h5"): a Monte Carlo killed with SIGKILL midway, then run again by
-- the same script, resumes from its checkpoint and ends with every query,
-- the samples' CSV included, identical to an uninterrupted run; so does one
-- stopped by Ctrl-C (SIGINT), whose checkpoint it saves on stopping. A PCE
-- resumed from a complete checkpoint runs nothing and fits the same. A
-- checkpoint of another scenario, sample count or function is refused,
-- naming the difference; one in a shard is refused.
local check = require "check"
local same, queries, refused = check.same, check.queries, check.refused
uq.quiet(true)
local mavuq = assert(arg[-1], "the program's path")
local dir = check.tempdir()

-- The ensemble is long against its first checkpoint (after a piece of 64
-- samples), so that the stop comes midway: 1500 samples, 250 under the
-- sanitizers (MAVUQ_SANITIZED), whose samples take 30 ms: the 186 after
-- that piece leave the stop more than 5 s.
local samples = os.getenv("MAVUQ_SANITIZED") and 250 or 1500
local scenario = string.format([[
uq.quiet(true)
local s = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05, "ax"), 0.2, 0.2 } },
  waypoints = { { 0, 0, 0 }, { 0.5, 0, 0.2 } }, speed = SPEED or 1 }
return s:montecarlo { samples = %d, outputs = { "rx" }, checkpoint = CHECKPOINT,
                      checkpoint_every = 0.1 }
]], samples)
local f = assert(io.open(dir .. "/run.lua", "w"))
f:write(scenario)
f:close()
local whole = assert(load(scenario))() -- no checkpoint: uninterrupted

-- Start the script on `file`, wait for its checkpoint, stop it with signal.
local function stop_midway(file, signal)
  assert(os.execute(string.format(
    "cd %s && (%q -e \"CHECKPOINT = '%s'\" run.lua >/dev/null 2>&1 & pid=$!; " ..
    "n=0; while [ ! -f %s ] && [ $n -lt 600 ]; do sleep 0.05; n=$((n + 1)); done; " ..
    "kill -%s $pid; wait $pid; true)", dir, mavuq, file, file, signal)))
  local part = uq.load(dir .. "/" .. file)
  print(string.format("checkpoint: SIG%s left %d of %d samples in %s", signal, part.done,
                      part.samples, file))
  assert(part.done > 0 and part.done < part.samples, "stopped midway: " .. part.done)
end
for _, case in ipairs { { "killed.h5", "KILL" }, { "stopped.h5", "INT" } } do
  stop_midway(case[1], case[2])
  assert(os.execute(string.format("cd %s && %q -e \"CHECKPOINT = '%s'\" run.lua >/dev/null",
                                  dir, mavuq, case[1])), "resumed")
  local resumed = uq.load(dir .. "/" .. case[1])
  same(queries(whole, dir .. "/whole"), queries(resumed, dir .. "/resumed"), case[2])
end

-- a PCE of a function: the second call finds every sample in the checkpoint
-- (each call runs g once at the nominal point, for the outputs' shape)
local calls = 0
local x = uq.normal(0, 1, "x")
local function g(v) calls = calls + 1 return v * v + v end
local path = dir .. "/pce.h5"
local first = uq.pce(g, { x }, { order = 2, samples = 20, checkpoint = path })
assert(calls == 21, calls .. " calls")
local again = uq.pce(g, { x }, { order = 2, samples = 20, checkpoint = path })
assert(calls == 22, "resumed from a complete checkpoint, still " .. calls .. " calls")
same(queries(first, dir .. "/pce1"), queries(again, dir .. "/pce2"), "the PCE")

-- what is refused, saying why
CHECKPOINT, SPEED = dir .. "/killed.h5", 1.5
refused({ "scenario:montecarlo: checkpoint", "was made by another ensemble",
          "here 'mission: speed = 1.5', there 'mission: speed = 1'" }, assert(load(scenario)))
SPEED = nil
refused({ "uq.pce: checkpoint", "was made by another ensemble", "function: bytecode" },
        uq.pce, function(v) return v end, { x }, { order = 2, samples = 20, checkpoint = path })
refused({ "uq.pce: checkpoint", "holds 20 samples of 1 inputs, this ensemble 30 of 1" },
        uq.pce, g, { x }, { order = 2, samples = 30, checkpoint = path })
refused({ "uq.pce: checkpoint_every: expected seconds in [0, 1e6], got -1" }, uq.pce, g, { x },
        { order = 2, samples = 20, checkpoint = path, checkpoint_every = -1 })
-- a number's text would outlive nothing that keeps it during the ensemble
refused({ "uq.pce: checkpoint: expected a file's path (a string), got number" }, uq.pce, g,
        { x }, { order = 2, samples = 20, checkpoint = 5 })
assert(not os.execute(string.format("cd %s && %q --shard 1/2 -e \"CHECKPOINT = 'x.h5'\" run.lua "
                                    .. "2>err", dir, mavuq)), "a checkpoint in a shard")
assert(check.read(dir .. "/err"):find("checkpoint: expected a whole ensemble in one process", 1,
                                      true), check.read(dir .. "/err"))

os.execute("rm -rf " .. dir)
print("checkpoint: killed and stopped ensembles resumed, every query identical; all checks passed")
