-- queries.lua [threads]: every query of every kind of result, printed
-- with all the digits of each number, so that two builds, two thread
-- counts or a plain run and `mpirun -n 2` can be compared with diff:
--   mavuq bench/queries.lua 1 > one.txt; mavuq bench/queries.lua 2 > two.txt
--   diff one.txt two.txt
-- The results: Monte Carlo of a scenario (stored samples, and moments
-- alone), of a Lua function, PCE by regression, by projection on a tensor
-- grid and on a Smolyak grid, sparse PCEs (lars, omp, ols), a surrogate of
-- data (uq.fit), pick-freeze Sobol indices, an enriched design, and a
-- result saved and loaded.
package.path = arg[0]:gsub("[^/]*$", "") .. "../tests/lua/?.lua;" .. package.path
local check = require "check"
local threads = tonumber(arg[1] or "1")
local rank = uq.rank()
if rank > 0 then -- every rank holds the same results; rank 0 prints and writes them
  io.output("/dev/null")
  check.read = function() return "" end
end
uq.quiet(true)
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir -p " .. dir))

-- Print value v (named path) with every number in %.17g, tables in key order.
local function emit(path, v)
  local t = type(v)
  if t == "table" then
    local keys = {}
    for k in pairs(v) do keys[#keys + 1] = k end
    table.sort(keys, function(a, b)
      if type(a) ~= type(b) then return type(a) == "number" end
      return a < b
    end)
    for _, k in ipairs(keys) do emit(path .. "." .. tostring(k), v[k]) end
  elseif t == "number" then
    io.write(path, " = ", string.format("%.17g", v), "\n")
  elseif t == "string" then
    io.write(path, " = ", (v:gsub(dir, "DIR"):gsub("\n", "\\n")), "\n")
  else
    io.write(path, " = ", tostring(v), "\n")
  end
end

local function show(name, r)
  emit(name, check.queries(r, dir .. "/" .. name))
end

-- What a result of moments alone answers.
local function show_moments(name, r)
  local q = { tostring = tostring(r), status = r.status, done = r.done }
  for _, o in ipairs(r:outputs()) do
    local times = r:times()
    local at = #times > 0 and o ~= "y" and times[math.max(1, #times // 2)] or nil
    q[o] = { mean = { r:mean(o, at) }, var = { r:var(o, at) }, std = { r:std(o, at) } }
  end
  emit(name, q)
end

local s = uq.scenario {
  plant = uq.plant.quadrotor { mass = uq.normal(0.429, 0.02, "mass") },
  controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.uniform(0.05, 0.15, "gust"), 0, 0 },
                                             frequency = { 2, 0, 0 } },
  waypoints = { { 0, 0, 1 }, { 1, 0, 1 } }, speed = 1, duration = 3,
}
local out = { outputs = { "rx", "vx" } }
local function with(t)
  for k, v in pairs(out) do t[k] = t[k] or v end
  t.threads = threads
  return t
end

show("mc", s:montecarlo(with { samples = 40, design = "lhs", seed = 3 }))
show_moments("mc_moments", s:montecarlo(with { samples = 600, design = "sobol", store = "moments" }))
show("pce_regression", s:pce(with { order = 2, samples = 30, seed = 5 }))
show("pce_tensor", s:pce(with { order = 2, design = "tensor" }))
show("pce_smolyak", s:pce(with { order = 2, design = "smolyak", level = 3 }))
for _, m in ipairs { "lars", "omp", "ols" } do
  show(m, s:surrogate(with { method = m, samples = 40, design = "sobol", max_order = 3 }))
end
local part = s:surrogate(with { method = "lars", samples = 24, design = "sobol", max_order = 2 })
show("enriched", part:enrich { samples = 16 })
emit("sobol", s:sobol(with { samples = 64, bootstrap = 20 }))

local x = { uq.normal(1, 2, "a"), uq.uniform(0, 1, "b") }
local f = function(a, b) return a + 2 * b + a * b * b end
local g = function(a, b) return { a, a * b, b * b } end
show("f_mc", uq.montecarlo(f, x, { samples = 50, design = "halton" }))
show_moments("f_moments", uq.montecarlo(f, x, { samples = 700, store = "moments" }))
show("g_pce", uq.pce(g, x, { order = 3, samples = 40 }))
show("g_sparse", uq.pce(f, x, { method = "lars", samples = 30, design = "sobol" }))
emit("f_sobol", uq.sobol(f, x, { samples = 100, bootstrap = 10 }))
local rows, ys = {}, {}
for i = 1, 30 do
  local a, b = 1 + 2 * math.sin(i), (i % 7) / 7
  rows[i], ys[i] = { a, b }, f(a, b)
end
show("fit", uq.fit { inputs = x, x = rows, y = ys, order = 2 })

local saved = s:pce(with { order = 2, samples = 30 })
if rank == 0 then saved:save(dir .. "/saved.h5") end
if rank == 0 then show("loaded", uq.load(dir .. "/saved.h5")) end
os.execute("rm -rf " .. dir)
