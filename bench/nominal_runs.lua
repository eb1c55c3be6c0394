-- nominal_runs.lua - what an ensemble costs besides its samples: the runs
-- of a closed loop, counted by a Lua disturbance (a run starts where its
-- time goes back to 0; a Lua model runs on one thread), for an ensemble
-- of 10 samples, 300 stored as moments, 200 with a checkpoint and a
-- 10-sample fit, and the wall time of the 10-sample ensemble (median of
-- 31). An ensemble of N samples needs N + 1 runs: the nominal one, which
-- gives the outputs' shape, and each sample once. Prints figures as the
-- C benchmarks do, so that compare.sh puts two builds side by side:
-- `mavuq bench/nominal_runs.lua`.
uq.quiet(true)
local runs, last = 0, nil
local count = uq.disturbance.define {
  name = "count_runs", params = { { name = "a", default = 0 } },
  force = function(t, _, p)
    if t == 0 and last ~= 0 then runs = runs + 1 end
    last = t
    return p.a, 0, 0
  end,
}
local s = uq.scenario {
  plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = count { a = uq.normal(0.1, 0.02) },
  waypoints = { { 0, 0, 0 }, { 1, 0, 1 } }, speed = 1, duration = 2,
}

-- The runs that f makes.
local function runs_of(f)
  runs, last = 0, nil
  f()
  return runs
end

local times = {}
for k = 1, 31 do
  local t0 = uq.clock()
  s:montecarlo { samples = 10, outputs = { "rx" } }
  times[k] = uq.clock() - t0
end
table.sort(times)
local checkpoint = os.tmpname()
os.remove(checkpoint)
local figures = {
  { "runs of a 10-sample ensemble", runs_of(function() s:montecarlo { samples = 10, outputs = { "rx" } } end), "runs" },
  { "runs of 300 stored as moments", runs_of(function()
      s:montecarlo { samples = 300, store = "moments", outputs = { "rx" } }
    end), "runs" },
  { "runs of 200 with a checkpoint", runs_of(function()
      s:montecarlo { samples = 200, checkpoint = checkpoint, outputs = { "rx" } }
    end), "runs" },
  { "runs of a 10-sample PCE fit", runs_of(function() s:pce { order = 1, samples = 10, outputs = { "rx" } } end), "runs" },
  { "10-sample ensemble", 1e3 * times[16], "ms" },
}
os.remove(checkpoint)
print("nominal_runs (a closed loop of 2 s, one random input)")
for _, f in ipairs(figures) do
  print(string.format("  %-40s  %.4g %s", f[1], f[2], f[3]))
end
