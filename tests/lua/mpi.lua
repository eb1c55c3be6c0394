-- mpi.lua MPIEXEC - ensembles spread over the ranks of an MPI job: the
-- script fixtures/split_study.lua run by `mpirun -n 2 mavuq` saves its
-- results (rank 0 writes them), and every query of them equals, bit for
-- bit, the result of the same script in one process: PCEs on one and on
-- two threads a rank, a Monte Carlo whose samples fail on both ranks
-- (reported with their reasons like local ones), a Lua function's; so do
-- ensembles streamed into moments (store = "moments"), and fits whose
-- sums the BLAS's threads would round differently (fixtures/blas_fits.lua:
-- every fit runs the BLAS on one thread) under mpirun -n 1 and -n 2. Only
-- rank 0 prints, and draws the progress bar of its share when the job's
-- stderr is a terminal; an error on any rank, or SIGTERM to the ranks,
-- stops the job with a failure.
local check = require "check"
local same, queries = check.same, check.queries
uq.quiet(true)
local mpiexec = assert(arg[1], "usage: mpi.lua MPIEXEC")
local mavuq = assert(arg[-1], "the program's path")
local fixtures = assert(arg[0]:match("^(.*)/[^/]*$"), "the test's directory") .. "/fixtures"
local dir = check.tempdir()
assert(os.execute(string.format("cp %q/split_study.lua %q", fixtures, dir)))
local f = assert(io.open(dir .. "/empty.lua", "w"))
f:close()
-- mpiexec, with the ranks' own sanitizer options when the build gives them
-- (MAVUQ_RANK_ASAN_OPTIONS: the full stacks that tell Open MPI's
-- allocations apart, which would slow this process's queries tenfold).
-- The leak check, whose full stacks make a rank's exit take seconds, runs
-- on the jobs of the two studies (split_study.lua, moments_study.lua: the
-- gathering and saving of results); the other jobs' ranks run with the
-- sanitizers' checks but MAVUQ_RANK_ASAN_QUICK_OPTIONS, without it.
local function launcher(options)
  return (options and string.format("ASAN_OPTIONS=%q ", options) or "")
         .. string.format("%q", mpiexec)
end
local launch = launcher(os.getenv("MAVUQ_RANK_ASAN_OPTIONS"))
local quick_launch = launcher(os.getenv("MAVUQ_RANK_ASAN_QUICK_OPTIONS")
                              or os.getenv("MAVUQ_RANK_ASAN_OPTIONS"))
local function job(code, file, ranks)
  local studies = file == nil or file == "moments_study.lua"
  return os.execute(string.format("cd %s && %s -n %d --oversubscribe %q -e %q %s "
                                  .. ">%s/stdout 2>%s/stderr", dir,
                                  studies and launch or quick_launch, ranks or 2, mavuq,
                                  code, file or "split_study.lua", dir, dir))
end
assert(job("SAVE = 'mpi'"), "the MPI job: " .. check.read(dir .. "/stderr"))
local _, printed = check.read(dir .. "/stdout"):gsub("printed once", "")
assert(printed == 1, "rank 0 alone prints: " .. printed .. " times")

local one = check.run_split_study(fixtures) -- the same script in this one process
assert(#one[3]:failures() > 0, "failed samples")
for k, r in ipairs(one) do
  same(queries(r, dir .. "/one" .. k), queries(uq.load(dir .. "/mpi" .. k .. ".h5"),
                                               dir .. "/mpi" .. k), "result " .. k)
end

-- streamed ensembles (store = "moments"): the ranks' pieces gathered and
-- folded in sample order give the moments of one process, which are those
-- of the samples kept
assert(os.execute(string.format("cp %q/moments_study.lua %q", fixtures, dir)))
assert(job("SAVE = 'mom'", "moments_study.lua"), "the MPI job: " .. check.read(dir .. "/stderr"))
local function run_moments(kept)
  KEPT = kept
  assert(load(check.read(fixtures .. "/moments_study.lua"), "@moments_study.lua"))()
  KEPT = nil
  return results
end
local streamed, kept = run_moments(false), run_moments(true)
for k, r in ipairs(streamed) do
  local mpi = uq.load(dir .. "/mom" .. k .. ".h5")
  assert(mpi.store == "moments" and mpi.done > mpi.samples // 2, "streamed result " .. k)
  same(check.moment_queries(r), check.moment_queries(mpi), "moments " .. k)
  local q, qk = check.moment_queries(r), check.moment_queries(kept[k])
  q.tostring, qk.tostring = nil, nil
  same(q, qk, "moments " .. k .. " against the samples kept")
end

-- a regression and a sparse PCE whose BLAS would run 2 threads alone (on
-- 2 cores) and 1 under mpirun give the same bits alone, on 1 rank and on 2
local function lines(text)
  local t = {}
  for l in text:gmatch("[^\n]+") do t[#t + 1] = l end
  return t
end
assert(os.execute(string.format("cp %q/blas_fits.lua %q", fixtures, dir)))
OUT = dir .. "/alone"
assert(load(check.read(fixtures .. "/blas_fits.lua"), "@blas_fits.lua"))()
local alone = lines(check.read(OUT))
assert(#alone == 100, "the moments of 2 fits of 50 outputs: " .. #alone .. " lines")
for ranks = 1, 2 do
  assert(job("OUT = 'ranks" .. ranks .. "'", "blas_fits.lua", ranks),
         "the MPI job: " .. check.read(dir .. "/stderr"))
  local got, differ, first = lines(check.read(dir .. "/ranks" .. ranks)), 0, nil
  for i = 1, math.max(#got, #alone) do
    if got[i] ~= alone[i] then
      differ, first = differ + 1, first or i
    end
  end
  assert(differ == 0, string.format("mpirun -n %d: %d of %d moments differ from one process's "
                                    .. "(first: line %d, %s against %s; BLAS threads alone: %d)",
                                    ranks, differ, #alone, first or 0, tostring(got[first]),
                                    tostring(alone[first]), uq.blas_threads()))
end

-- The progress bar: under mpirun rank 0 alone draws it, for its share (of
-- 301 samples on 2 ranks, rank 0 runs floor(301 / 2) = 150, rank 1 151),
-- when the job's stderr is a terminal (script(1) gives mpirun one), as one
-- process draws it for its 301; and not when the job's stderr is a file.
assert(os.execute("command -v script >/dev/null"), "script(1) (util-linux) runs the bar's job")
f = assert(io.open(dir .. "/bar.lua", "w"))
f:write([[
local r = uq.montecarlo(function(x) return x end, { uq.normal(0, 1) }, { samples = 301 })
print(r.done)
]])
f:close()
local function on_terminal(command)
  f = assert(io.open(dir .. "/bar.sh", "w"))
  f:write("cd ", dir, " && ", command, "\n")
  f:close()
  assert(os.execute(string.format("script -qec 'sh %s/bar.sh' /dev/null >%s/terminal </dev/null",
                                  dir, dir)), "the job on a terminal")
  return check.read(dir .. "/terminal")
end
local terminal = on_terminal(string.format("%s -n 2 --oversubscribe %q bar.lua", quick_launch,
                                           mavuq))
assert(terminal:find("%]%s+150/150 on rank 0 of 2%s+[%d.]+ runs/s"), "rank 0's bar: " .. terminal)
assert(not terminal:find("151/151", 1, true), "rank 1 draws no bar: " .. terminal)
assert(terminal:find("301\r?\n"), "the job ran: " .. terminal)
local alone = on_terminal(string.format("%q bar.lua", mavuq))
assert(alone:find("%]%s+301/301%s+[%d.]+ runs/s"), "one process's bar: " .. alone)
assert(job("", "bar.lua"), check.read(dir .. "/stderr"))
assert(not check.read(dir .. "/stderr"):find("runs/s", 1, true), "no bar into a file")

-- uq.rank() is the rank's own; an error on rank 1 alone, while rank 0 waits
-- for it in the first ensemble, stops the whole job
assert(job("print('rank', uq.rank())", "empty.lua"), check.read(dir .. "/stderr"))
assert(check.read(dir .. "/stdout") == "rank\t0\t2\n", "rank 0 of 2 prints its rank")
assert(not job("if uq.rank() == 1 then error('stop here') end"), "the job failed")

-- ranks that would run different ensembles are refused before any sample
-- runs, naming the difference: other seeds, other functions; and an
-- ensemble entered by one rank alone is reported and stops the job rather
-- than waiting forever
local function refused_job(code, words)
  assert(not job(code, "empty.lua"), "the job failed: " .. code)
  local err = check.read(dir .. "/stderr")
  for _, w in ipairs(words) do assert(err:find(w, 1, true), w .. " in: " .. err) end
end
refused_job("uq.montecarlo(function(x) return x end, { uq.normal(0, 1) }, "
            .. "{ samples = 10, seed = 1 + uq.rank() })",
            { "uq.montecarlo: the ranks run different ensembles: rank 0 'streams: seed 1', "
              .. "rank 1 'streams: seed 2'" })
refused_job("uq.montecarlo(load('return function(x) return x + ' .. uq.rank() .. ' end')(), "
            .. "{ uq.normal(0, 1) }, { samples = 10 })",
            { "the ranks run different ensembles: rank 0 'function: bytecode",
              "rank 1 'function: bytecode" })
refused_job("if uq.rank() == 0 then uq.montecarlo(function(x) return x end, "
            .. "{ uq.normal(0, 1) }, { samples = 10 }) end",
            { "rank 1 ended its script while rank 0 entered its ensemble 1" })

-- SIGTERM to the ranks (what SLURM sends a job's tasks) stops both: the
-- ensemble stops, the script at its next line, the job with a failure.
-- Its 20 000 samples are far more than the ranks run in the second before
-- the signal (a few hundred); a million took them up to 14 s after it,
-- setting aside the result of that size.
f = assert(io.open(dir .. "/long.lua", "w"))
f:write([[
uq.quiet(true)
local s = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05), 0.2, 0.2 } },
  waypoints = { { 0, 0, 0 }, { 2, 0, 1 } }, speed = 1 }
local pid = assert(io.open("/proc/self/stat")):read("n")
local mark = assert(io.open("pid" .. uq.rank(), "w"))
mark:write(pid, "\n")
mark:close()
local r = s:montecarlo { samples = 20000, outputs = { "rx" } }
print("not reached", r.done)
]])
f:close()
assert(os.execute(string.format("cd %s && (%s -n 2 --oversubscribe %q long.lua >stdout 2>stderr "
                                .. "& job=$!; n=0; while [ ! -f pid0 -o ! -f pid1 ] && "
                                .. "[ $n -lt 600 ]; do sleep 0.1; n=$((n + 1)); done; sleep 1; "
                                .. "kill -TERM $(cat pid0) $(cat pid1); wait $job; "
                                .. "echo $? >status)", dir, quick_launch, mavuq)))
assert(tonumber(check.read(dir .. "/status")) ~= 0, "the stopped job fails")
assert(check.read(dir .. "/stderr"):find("interrupted", 1, true), check.read(dir .. "/stderr"))
assert(not check.read(dir .. "/stdout"):find("not reached", 1, true), "the script stopped")

os.execute("rm -rf " .. dir)
print("mpi: 4 results of a 2-rank job equal one process's, every query, and the moments "
      .. "of 2 fits on 1 and 2 ranks; all checks passed")
