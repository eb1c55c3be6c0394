-- fuzz.lua - seeded random calls of the whole Lua API: every function of
-- the uq table and every method of every mavuq object, with numbers (0,
-- NaN, inf, huge, integers beyond 2^53), strings (empty, with NUL bytes,
-- long, names the API knows), nested and cyclic tables, option tables,
-- functions (that fail, yield, collect garbage, call the API again) and
-- mavuq objects of every type as arguments. Objects that calls return join
-- the pool. The process must not crash (the sanitizer build makes every
-- memory or undefined-behaviour error a crash), and every error must be a
-- string that names the function called and is not luaL's "'?'".
--
--   mavuq fuzz.lua [seed [calls]]      (defaults: 1, 5000)
--
-- It writes files (CSVs, plots) into the current directory: run it in an
-- empty one. With MAVUQ_FUZZ_LOG=file each call is written to file before
-- it is made, so that the last line of a crashed run is its reproducer.
local seed, ncalls = tonumber(arg[1]) or 1, tonumber(arg[2]) or 5000
math.randomseed(seed)
local rnd = math.random
local log = os.getenv("MAVUQ_FUZZ_LOG") and assert(io.open(os.getenv("MAVUQ_FUZZ_LOG"), "w"))
uq.quiet(true)

local function pick(list)
  return list[rnd(#list)]
end

-- ---- values -------------------------------------------------------------

-- Numbers: small ones often, so that what is accepted stays cheap to run.
local numbers = { 0, 1, 2, 3, -1, 0.5, 1.5, 0.01, 1e-9, 1e-300, 5e-324, 1e308, -1e308, 1e9,
                  2 ^ 53 + 1, 2 ^ 62, 2 ^ 63, -2 ^ 63, math.maxinteger, math.mininteger,
                  math.huge, -math.huge, 0 / 0, 4, 5, 0.3, 0.02 }
local strings = { "", "x", "a", "rz", "vz", "rx", "y", "mass", "rmse_x", "iadu_phi", "x1",
                  "mc", "lhs", "halton", "sobol", "tensor", "smolyak", "uniform", "none",
                  "times", "modes", "lars", "omp", "ols", "pce_regression", "pce_projection",
                  "quadrotor", "mpc", "pid", "openloop", "sine_gust", "wind", "dryden",
                  "one_cosine", "define", "plant", "controller", "disturbance", "surrogate",
                  "a\0b", "rz\0x", ("x"):rep(3000), "%s%n%d%", "'; rm -rf x", "\255\254",
                  "out.csv", "out.svg", "out.png", "out.h5", "sub/none/out.csv", "/dev/full",
                  "/nonexistent/out.csv", "<", ">", "total", "first", "seed_table2" }
local keys = { "samples", "order", "outputs", "design", "seed", "threads", "level", "method",
               "truncation", "q", "plant", "controller", "disturbance", "waypoints", "speed",
               "duration", "floor", "dt", "output_rate", "name", "params", "force", "torque",
               "wind", "mass", "amplitude", "frequency", "result", "output", "file", "csv",
               "sigmas", "min_order", "max_order", "units", "default", "min", "max",
               "interaction", "compression", "transform", "series", "scramble",
               "rotor_speeds", "preset", "horizon", "inertia", "k_f", "compare", "title",
               "t", "total", "speed", "position", "mode", "bins", "names", "checkpoint",
               "checkpoint_every" }

-- What the __index of a table below raises: a user's error that reaches
-- the caller as it is (it is not the API's to rename).
METAMETHOD = "fuzz: a table's __index failed on "
local pool = {}          -- mavuq objects made so far
local functions          -- forward: functions to give the API
local depth = 0          -- nesting of API calls made by the functions below
local value              -- forward: a random value

local cyclic = {}
cyclic.self, cyclic[1] = cyclic, cyclic
local function deep(n)
  local t = {}
  for _ = 1, n do t = { t } end
  return t
end
local long_array = {}
for i = 1, 1000 do long_array[i] = i / 1000 end

-- Values that an option of this name accepts, now and then, so that calls
-- get past their first check: the pool's objects of a kind (by their
-- tostring), small counts, known names.
local function pooled(pattern)
  return function()
    local found = {}
    for _, o in ipairs(pool) do
      if tostring(o):find(pattern) then found[#found + 1] = o end
    end
    return #found > 0 and pick(found) or nil
  end
end
local function one_of(list) return function() return pick(list) end end
local plausible = {
  samples = function() return rnd(2, 6) end,
  order = function() return rnd(0, 3) end,
  level = function() return rnd(1, 3) end,
  min_order = function() return rnd(1, 2) end,
  max_order = function() return rnd(1, 3) end,
  outputs = function() return { pick { "rz", "vz", "rx", "y", "rmse_x", "max_tilt" } } end,
  output = one_of { "rz", "vz", "y", "rmse_x" },
  design = one_of { "mc", "lhs", "halton", "sobol", "tensor", "smolyak" },
  method = one_of { "lars", "omp", "ols", "pce_regression", "pce_projection" },
  plant = pooled("plant"),
  controller = pooled("controller"),
  disturbance = pooled("disturbance"),
  result = pooled("samples"),
  compare = pooled("samples"),
  mass = function() return rnd(2) == 1 and uq.normal(0.43, 0.01) or 0.43 end,
  checkpoint = function() return pick { "ck.h5", "out.csv", "sub/none/ck.h5" } end,
  waypoints = function() return { { 0, 0, 0 }, { 0, 0, 0.02 } } end,
  speed = function() return 1 end,
  duration = function() return 0.01 * rnd(1, 3) end,
  seed = function() return rnd(1, 99) end,
  threads = function() return rnd(1, 2) end,
  name = one_of { "gust", "x", "drift" },
  force = function() return pick(functions) end,
  file = one_of { "out.svg", "out.png", "out.csv" },
  csv = one_of { "data.csv", "out.svg" },
}

-- A random table: an array, an option table, a point list, or odd ones.
local function random_table(level)
  local kind = rnd(9)
  if kind == 1 then return {} end
  if kind == 2 then return cyclic end
  if kind == 3 then return deep(200) end
  if kind == 4 then return long_array end
  if kind == 5 then
    return { { 0, 0, 0 }, { rnd(0, 1), rnd(0, 1), rnd(0, 1) } }
  end
  local t = {}
  if kind == 6 then
    for i = 1, rnd(0, 4) do t[i] = value(level + 1) end
    return t
  end
  if kind == 7 then
    return setmetatable({}, { __index = function(_, k) error(METAMETHOD .. tostring(k)) end,
                              __len = function() return 3 end })
  end
  for _ = 1, rnd(1, 4) do
    local k = pick(keys)
    t[k] = (rnd(3) > 1 and plausible[k]) and plausible[k]() or value(level + 1)
  end
  return t
end

-- A random call of the API (defined below), made by the functions the
-- API is given: a run inside a run, an ensemble inside a model.
local random_call

functions = {
  function() end,
  function() return 0 end,
  function(...) return ... end,
  function() return 0 / 0 end,
  function() return math.huge, 1, 2 end,
  function() error("boom") end,
  function() error(setmetatable({}, { __tostring = function() return "table boom" end })) end,
  function() error() end,
  function() return {} end,
  function() return { 1, 2, "x" } end,
  function() collectgarbage() return 0, 0, 0 end,
  function() coroutine.yield(1) end,
  function(...) if depth < 2 then pcall(random_call) end return 0, 0, 0 end,
  function(a) return a, a, a end,
}

function value(level)
  level = level or 0
  local kind = rnd(level > 1 and 6 or 9)
  if kind == 1 then return pick(numbers) end
  if kind == 2 then return pick(strings) end
  if kind == 3 then return nil end
  if kind == 4 then return rnd(2) == 1 end
  if kind == 5 then return rnd() * 3 end
  if kind == 6 then return #pool > 0 and pick(pool) or 0 end
  if kind == 7 then return pick(functions) end
  return random_table(level)
end

-- ---- targets ------------------------------------------------------------

local targets = {}       -- { name, fn, short }: the uq table's functions
local function walk(t, path, level)
  for k, v in pairs(t) do
    local p = path .. "." .. k
    if type(v) == "function" then
      targets[#targets + 1] = { name = p, fn = v, short = k }
    elseif type(v) == "table" and level < 2 then
      walk(v, p, level + 1)
    end
  end
end
walk(uq, "uq", 0)
table.sort(targets, function(a, b) return a.name < b.name end) -- pairs' order is not seeded

-- The methods of object o (from its __complete): names whose value is a function.
local function methods(o)
  local mt = getmetatable(o)
  if type(mt) ~= "table" or type(mt.__complete) ~= "function" then return {} end
  local ok, names = pcall(mt.__complete, o)
  local list = {}
  for _, n in ipairs(ok and names or {}) do
    local okf, f = pcall(function() return o[n] end)
    if okf and type(f) == "function" then list[#list + 1] = n end
  end
  return list
end

-- Keep v in the pool when it is a mavuq object cheap to work with, at most
-- 12 of a type (models would crowd out the rest).
local per_type = {}
local function keep(v)
  if type(v) ~= "userdata" then return end
  local mt = getmetatable(v) or "none"
  if (per_type[mt] or 0) >= 12 then return end
  local ok, duration = pcall(function() return v.duration end)
  if ok and type(duration) == "number" and duration > 0.05 then return end -- a long scenario
  local okn, n = pcall(function() return v.samples end)
  if okn and type(n) == "number" and n > 2000 then return end
  per_type[mt] = (per_type[mt] or 0) + 1
  pool[#pool + 1] = v
end

-- The first pool: a default of every component, random inputs, short
-- scenarios, a run and results.
for _, c in ipairs(uq.components()) do
  if uq[c.kind] and uq[c.kind][c.name] then keep(uq[c.kind][c.name] {}) end
end
local xi, a, b = uq.normal(0, 1, "xi"), uq.uniform(0, 1, "a"), uq.lognormal(0, 0.1, "b")
keep(xi) keep(a) keep(b)
local Q = uq.plant.quadrotor {}
local short = uq.scenario { plant = Q, controller = uq.controller.openloop {}, duration = 0.01 }
local gusty = uq.scenario { plant = uq.plant.quadrotor { mass = uq.normal(0.45, 0.01) },
  controller = uq.controller.pid {}, waypoints = { { 0, 0, 0 }, { 0, 0, 0.02 } }, speed = 1,
  disturbance = uq.disturbance.sine_gust { amplitude = { xi, 0, 0 } } }
local flight = uq.scenario { plant = Q, controller = uq.controller.mpc {},
  waypoints = { { 0, 0, 0 }, { 0, 0, 0.02 } }, speed = 1 }
keep(short) keep(gusty) keep(flight)
keep(short:run()) keep(gusty:run())
keep(gusty:montecarlo { samples = 4 })
keep(gusty:pce { order = 1, samples = 6 })
keep(uq.pce(function(x, y) return x + y * y end, { a, b }))
keep(uq.montecarlo(function(x) return { x, 2 * x } end, { xi }, { samples = 5 }))

-- ---- calls --------------------------------------------------------------

-- A table of plausible options (names), with now and then one of them
-- replaced by any value and a stray key added.
local function options(...)
  local t = {}
  for _, k in ipairs { ... } do
    if rnd(6) > 1 then t[k] = plausible[k] and plausible[k]() or value(1) end
  end
  if rnd(4) == 1 then t[pick { ... }] = value(1) end
  if rnd(6) == 1 then t[pick(keys)] = value(1) end
  return t
end
-- An m x m matrix with r off the diagonal: a correlation matrix for
-- -1/(m - 1) < r < 1.
local function correlation(m, r)
  local R = {}
  for i = 1, m do
    R[i] = {}
    for j = 1, m do R[i][j] = i == j and 1 or r end
  end
  return R
end
local function inputs()
  local list = {}
  for i = 1, rnd(1, 3) do
    list[i] = pick { uq.normal(0, 1, "n" .. i), uq.uniform(-1, 1, "u" .. i),
                     uq.lognormal(0, 0.2, "l" .. i), uq.gamma(2, 1, "g" .. i), value(1) }
  end
  if #list >= 2 and rnd(3) == 1 then pcall(uq.correlate, list, correlation(#list, 0.4)) end
  return list
end
local function scenario_options()
  local t = options("plant", "controller", "disturbance")
  if rnd(2) == 1 then
    t.waypoints, t.speed = plausible.waypoints(), plausible.speed()
  else
    t.duration = plausible.duration()
  end
  return t
end
local function small_function()
  return pick { function(x) return x end, function(x, y) return x + (y or 0) ^ 2 end,
                function(x) return { x, x * x } end, pick(functions) }
end

-- Plausible arguments of some functions and methods (by name), used for
-- half of their calls.
local templates = {
  scenario = function() return { scenario_options() } end,
  simulate = function() return { scenario_options() } end,
  normal = function() return { value(), value(), value() } end,
  pce = function(o)
    if o then return { o, options("order", "samples", "design", "level", "outputs", "method") } end
    return { small_function(), inputs(), options("order", "samples", "design", "method") }
  end,
  montecarlo = function(o)
    if o then return { o, options("samples", "design", "seed", "outputs", "threads") } end
    return { small_function(), inputs(), options("samples", "design", "seed", "checkpoint") }
  end,
  surrogate = function(o)
    return { o, options("method", "samples", "max_order", "design", "outputs") }
  end,
  refit = function(o) return { o, options("method", "order", "max_order") } end,
  enrich = function(o) return { o, options("samples") } end,
  mean = function(o) return { o, plausible.output(), pick { nil, 0.01, 1 } } end,
  quantile = function(o)
    return { o, plausible.output(), pick { 0.5, 0, 1, 2, { 0.1, 0.9 }, { 0.5, "x" } }, 0.01,
             pick { nil, { draws = rnd(1, 50) }, { ci = pick(numbers) } } }
  end,
  sobol = function(o)
    if not o then return { small_function(), inputs(), options("samples", "bootstrap", "seed") } end
    return { o, plausible.output(), 0.01, pick { nil, { bootstrap = rnd(2, 5) }, value(1) } }
  end,
  probability = function(o)
    return { o, plausible.output(), pick { "<", ">", "=" }, pick(numbers), pick { 0.01, 1 } }
  end,
  pdf = function(o)
    return { o, plausible.output(), 0.01, pick { { points = rnd(2, 9) }, { bandwidth = pick(numbers) },
                                                 { at = { 0, 1 } }, value(1) } }
  end,
  fit = function()
    local rows, ys = {}, {}
    for i = 1, rnd(1, 8) do
      rows[i] = { pick(numbers), rnd() }
      ys[i] = rnd(3) == 1 and pick(numbers) or rnd()
    end
    return { { inputs = inputs(), x = rnd(4) == 1 and pick(strings) or rows, y = ys,
               method = plausible.method(), order = rnd(0, 2) } }
  end,
  eval = function(o) return { o, { 0, 0, 0 } } end,
  write_csv = function(o) return { o, plausible.file(), pick { nil, { "rz" } } } end,
  save = function(o) return { o, pick { "out.h5", "sub/none/out.h5", "/dev/full" } } end,
  load = function() return { pick { "out.h5", "out.csv", "none.h5" } } end,
  merge = function() return { pick { { "out.h5" }, { "out.h5", "out.h5" }, { "none.h5" }, {} } } end,
  tunnel = function() return { options("result", "output", "file", "csv", "compare") } end,
  histogram = function() return { options("result", "output", "file", "csv") } end,
  sobol_plot = function() return { options("result", "output", "file") } end,
  define = function() return { options("name", "force") } end,
  correlate = function()
    local list = inputs()
    local R = correlation(#list, pick { 0, 0.5, -0.5, -0.9, 0.99, 1, 2, 0 / 0 })
    if rnd(4) == 1 then R[rnd(#R)] = value(1) end
    return { list, R }
  end,
}
templates.uniform, templates.lognormal = templates.normal, templates.normal

local function describe(v)
  local t = type(v)
  if t == "string" then return #v > 40 and string.format("%q..(%d)", v:sub(1, 20), #v)
                                       or string.format("%q", v) end
  if t == "userdata" then return (tostring(v):gsub("\n.*", ""):sub(1, 50)) end
  if t == "table" then
    if v == cyclic then return "cyclic" end
    local parts = {}
    for k, x in pairs(v) do
      if #parts > 6 then parts[#parts + 1] = "..." break end
      parts[#parts + 1] = tostring(k) .. "=" .. (type(x) == "table" and "{..}" or tostring(x))
    end
    return "{" .. table.concat(parts, ", ") .. "}"
  end
  return tostring(v)
end

-- A random call: a function of uq, or a method of a pooled object (its
-- object first, or now and then another value). Returns its description,
-- the function's short name, and the function with its arguments.
local function make_call()
  local args, name, short, fn = {}, nil, nil, nil
  if #pool > 0 and rnd(2) == 1 then
    local o = pick(pool)
    local ms = methods(o)
    if #ms > 0 then
      short = pick(ms)
      fn = o[short]
      name = describe(o) .. ":" .. short
      args[1] = rnd(8) == 1 and value() or o
    end
  end
  if not fn then
    local t = pick(targets)
    name, short, fn = t.name, t.short, t.fn
  end
  local n
  local template = templates[short]
  if template and rnd(2) == 1 then
    args = template(args[1])
    n = 0
    for k in pairs(args) do n = math.max(n, k) end
  else
    for i = #args + 1, #args + rnd(0, 3) do args[i] = value() end
    n = #args
    for i = 1, n do if args[i] == nil then n = i end end
  end
  return name, short, fn, args, n
end

local calls, errors, problems, succeeded = 0, 0, {}, {}

-- Is msg what an error of the API must be: a string that names the
-- function called, without luaL's '?' (or a table's own __index error)?
local function named(msg, short)
  return type(msg) == "string" and not msg:find("'?'", 1, true) and
         (msg:find(short, 1, true) ~= nil or msg:find(METAMETHOD, 1, true) ~= nil)
end

function random_call()
  depth = depth + 1
  local name, short, fn, args, n = make_call()
  local ok, r1 = pcall(fn, table.unpack(args, 1, n))
  depth = depth - 1
  if ok then keep(r1) end
  return ok
end

for i = 1, ncalls do
  local name, short, fn, args, n = make_call()
  local text
  if log then
    local parts = {}
    for k = 1, n do parts[k] = describe(args[k]) end
    text = string.format("%d %s(%s)", i, name, table.concat(parts, ", "))
    log:write(text, "\n")
    log:flush()
  end
  local co = coroutine.wrap(function() return pcall(fn, table.unpack(args, 1, n)) end)
  local ok, r1, r2 = co()
  calls = calls + 1
  if ok == 1 then ok = true end -- a function yielded from inside the call
  if ok then
    keep(r1) keep(r2)
    succeeded[short] = (succeeded[short] or 0) + 1
  else
    errors = errors + 1
    if not named(r1, short) and #problems < 40 then
      problems[#problems + 1] = string.format("%s: %s", name, tostring(r1))
    end
  end
  if i % 500 == 0 then collectgarbage() end
  if rnd(150) == 1 and #pool > 0 then -- close an object (a to-be-closed variable): later
    local o = pick(pool)                -- calls on it must be refused, not crash
    local mt = getmetatable(o)
    if type(mt) == "table" and mt.__close then
      do local closing <close> = o end -- luacheck: ignore
      if log then log:write("closed ", describe(o), "\n") end
    end
  end
end
collectgarbage()

-- the summary goes to stderr: help() and the printing calls fill stdout
io.stderr:write(string.format("fuzz: seed %d, %d calls, %d errors, %d objects in the pool\n",
                              seed, calls, errors, #pool))
local names = {}
for k, v in pairs(succeeded) do names[#names + 1] = k .. " " .. v end
table.sort(names)
io.stderr:write("fuzz: calls that succeeded: ", table.concat(names, ", "), "\n")
if #problems > 0 then
  error("errors that do not name the function called:\n  " .. table.concat(problems, "\n  "))
end
io.stderr:write("fuzz: all checks passed\n")
