-- streaming.lua - the cost of a Monte Carlo with store = "moments" against
-- its sample count: a Lua function of two inputs returning a series of 10
-- values, 10^4, 10^5 and 10^6 runs, each size in a process of its own
-- (`mavuq -e N=... streaming.lua`), 3 rounds, kept samples beside it up to
-- 10^5. Prints the medians of the time and of the peak resident memory
-- (VmHWM) above the process's own at the start, per size, and the time
-- per run: linear time, memory that grows only by the design's points.
local function peak_mb()
  local f = assert(io.open("/proc/self/status"))
  local status = f:read("a")
  f:close()
  return tonumber(status:match("VmHWM:%s*(%d+)")) / 1024
end

if N then -- one measure, in this process
  local inputs = { uq.normal(1, 2, "a"), uq.uniform(0, 1, "b") }
  local function f(a, b)
    local y = {}
    for k = 1, 10 do y[k] = a * k + b * b end
    return y
  end
  local base = peak_mb()
  local t0 = uq.clock()
  local r = uq.montecarlo(f, inputs, { samples = N, store = STORE })
  print(string.format("%.4f %.2f %d", uq.clock() - t0, peak_mb() - base, r.done))
  return
end

local mavuq = assert(arg[-1], "the program's path")
local script = arg[0]
local function measure(n, store)
  local p = assert(io.popen(string.format("%q -e 'N = %d; STORE = %q' %q 2>&1", mavuq, n, store,
                                          script)))
  local out = p:read("a")
  p:close()
  local seconds, mb, done = out:match("([%d.]+) ([%d.%-]+) (%d+)")
  assert(tonumber(done) == n, "the run: " .. out)
  return tonumber(seconds), tonumber(mb)
end

print(string.format("%-8s %9s %10s %12s %12s", "store", "runs", "time [s]", "us per run",
                    "memory [MB]"))
for _, case in ipairs { { "moments", 1e4 }, { "moments", 1e5 }, { "moments", 1e6 },
                        { "samples", 1e4 }, { "samples", 1e5 } } do
  local store, n = case[1], math.tointeger(case[2])
  local t, m = {}, {}
  for round = 1, 3 do t[round], m[round] = measure(n, store) end
  table.sort(t)
  table.sort(m)
  print(string.format("%-8s %9d %10.3f %12.3f %12.1f", store, n, t[2], t[2] / n * 1e6, m[2]))
end
