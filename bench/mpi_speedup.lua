-- mpi_speedup.lua MPIEXEC - the speed-up of an MPI ensemble: a Monte Carlo
-- of the seed's mission (scenarios/seed.lua, its six-germ gust, every
-- channel recorded, one thread a rank) under `mpirun -n 1` and `-n 2`,
-- alternating, 3 rounds. Prints each job's ensemble time (rank 0's clock
-- around s:montecarlo, after the ranks gathered), the medians and their
-- ratio (target >= 1.8 on 2 cores).
local mpiexec = assert(arg[1], "usage: mpi_speedup.lua MPIEXEC")
local mavuq = assert(arg[-1], "the program's path")
local scenarios = assert(arg[0]:match("^(.*)/[^/]*$"), "the script's directory") .. "/../scenarios"
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir -p " .. dir))
local job = dir .. "/job.lua"
local f = assert(io.open(job, "w"))
f:write(string.format([[
package.path = %q .. "/?.lua;" .. package.path
local seed = require "seed"
uq.quiet(true)
local s = seed.scenario(1, 30)
local t0 = uq.clock()
local r = s:montecarlo { samples = 400, threads = 1 }
print(string.format("%%.3f %%d", uq.clock() - t0, r.done))
]], scenarios))
f:close()

local function run(ranks)
  local p = assert(io.popen(string.format("%q -n %d --oversubscribe %q %q 2>&1", mpiexec, ranks,
                                          mavuq, job)))
  local out = p:read("a")
  p:close()
  local seconds, done = out:match("([%d.]+) (%d+)")
  assert(seconds and tonumber(done) == 400, "the job: " .. out)
  return tonumber(seconds)
end

local times = { [1] = {}, [2] = {} }
for round = 1, 3 do
  for _, ranks in ipairs { 1, 2 } do
    local t = run(ranks)
    times[ranks][round] = t
    print(string.format("round %d, %d rank(s) x 1 thread: %.3f s", round, ranks, t))
  end
end
for _, ranks in ipairs { 1, 2 } do table.sort(times[ranks]) end
local one, two = times[1][2], times[2][2]
print(string.format("400 runs of the seed's mission: median %.3f s on 1 rank, %.3f s on 2; "
                    .. "speed-up %.2f (target >= 1.8)", one, two, one / two))
os.execute("rm -rf " .. dir)
