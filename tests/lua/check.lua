-- check.lua - what the Lua tests share: near() and refused() assertions,
-- seeded normal noise, a file's content, every query of a result and a deep comparison, a
-- scenario that fails some samples, one under a random gust, and the Ishigami function with
-- its analytic indices.
local check = {}

-- got within tol of want, or an error naming what.
function check.near(got, want, tol, what)
  assert(math.abs(got - want) <= tol,
         string.format("%s: got %.17g, want %.17g (tol %g)", what, got, want, tol))
end

-- A deterministic source of standard normal deviates: Box-Muller on a
-- seeded linear congruential sequence (the same numbers on every machine).
function check.normal_noise(seed)
  local state = seed
  return function()
    local u = {}
    for k = 1, 2 do
      state = (state * 1103515245 + 12345) % 2147483648
      u[k] = (state + 0.5) / 2147483648
    end
    return math.sqrt(-2 * math.log(u[1])) * math.cos(2 * math.pi * u[2])
  end
end

-- f(...) raises an error whose message contains every string of want.
function check.refused(want, f, ...)
  local ok, msg = pcall(f, ...)
  assert(not ok, "accepted, wanted an error with: " .. table.concat(want, " | "))
  for _, w in ipairs(want) do
    assert(msg:find(w, 1, true), string.format("message %q lacks %q", msg, w))
  end
end

-- The whole content of a file, as bytes.
function check.read(path)
  local f = assert(io.open(path, "rb"))
  local text = f:read("a")
  f:close()
  return text
end

-- The Ishigami function (a = 7, b = 0.1) of three inputs uniform on
-- [-pi, pi], with its analytic variance and Sobol shares:
--   V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2,
--   V2 = a^2/8, V3 = 0, V13 = 8 b^2 pi^8 / 225, V12 = V23 = 0; mean a/2.
function check.ishigami()
  local pi, a, b = math.pi, 7, 0.1
  local V = a ^ 2 / 8 + b * pi ^ 4 / 5 + b ^ 2 * pi ^ 8 / 18 + 0.5
  return {
    f = function(x1, x2, x3)
      return math.sin(x1) + a * math.sin(x2) ^ 2 + b * x3 ^ 4 * math.sin(x1)
    end,
    inputs = { uq.uniform(-pi, pi, "x1"), uq.uniform(-pi, pi, "x2"), uq.uniform(-pi, pi, "x3") },
    mean = a / 2, V = V,
    S1 = 0.5 * (1 + b * pi ^ 4 / 5) ^ 2 / V, S2 = a ^ 2 / 8 / V, S13 = 8 * b ^ 2 * pi ^ 8 / 225 / V,
  }
end

-- The coverage counts covered[kind][name] of the first and total indices
-- of x1, x2, x3 as one line "first x1 94, ...", each checked to be at least
-- enough of reps (what names the estimator in the error).
function check.coverage(covered, enough, reps, what)
  local line = {}
  for _, kind in ipairs { "first", "total" } do
    for _, name in ipairs { "x1", "x2", "x3" } do
      line[#line + 1] = string.format("%s %s %d", kind, name, covered[kind][name])
      assert(covered[kind][name] >= enough, string.format("%s %s %s covered %d of %d", what,
                                                          kind, name, covered[kind][name], reps))
    end
  end
  return table.concat(line, ", ")
end

-- A new empty directory (its path), for a test's files.
function check.tempdir()
  local dir = os.tmpname()
  os.remove(dir)
  assert(os.execute("mkdir -p " .. dir))
  return dir
end

-- The ensembles fixtures/split_study.lua makes (in the global results),
-- run in this process as the chunk "@split_study.lua": the chunk name of
-- the script another process runs, so that error positions in failure
-- reasons are the same.
function check.run_split_study(fixtures)
  assert(load(check.read(fixtures .. "/split_study.lua"), "@split_study.lua"))()
  return results
end

-- A scenario of 0.2 s: a quadrotor hovering at 10 m (rotors at the hover
-- speed) pushed by a Lua disturbance of force 0.1 x, x ~ N(0, 1) its random
-- input, which fails the samples of x > 0.8 at t = 0.05 s. Made once (its
-- disturbance is registered by name).
local flaky_scenario
function check.flaky_scenario()
  if flaky_scenario then return flaky_scenario end
  local q = uq.plant.quadrotor { position = { 0, 0, 10 } }
  local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
  q.rotor_speeds = { w, w, w, w }
  local flaky = uq.disturbance.define {
    name = "flaky", params = { { name = "x", default = 0 } },
    force = function(t, state, p)
      if p.x > 0.8 and t > 0.05 then error("gave up at x = " .. p.x) end
      return 0.1 * p.x, 0, 0
    end }
  flaky_scenario = uq.scenario { plant = q, duration = 0.2,
                                 controller = uq.controller.openloop { speed = { w, w, w, w } },
                                 disturbance = flaky { x = uq.normal(0, 1, "x") } }
  return flaky_scenario
end

-- A mission of 1 m up then 1 m along x at speed (m/s), then 3 s of hover,
-- under a sine gust of two random germs: xi1 in the x amplitude, xi4 in
-- the x frequency.
function check.gust_scenario(speed)
  return uq.scenario {
    plant = uq.plant.quadrotor {}, controller = uq.controller.mpc {},
    disturbance = uq.disturbance.sine_gust {
      amplitude = { 0.2 + 0.1 * uq.normal(0, 1, "xi1"), 0.2, 0.2 },
      frequency = { math.pi + 0.3 * uq.normal(0, 1, "xi4"), math.pi, math.pi } },
    waypoints = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 } }, speed = speed }
end

-- The name of the element at keys[1..depth] of what.
local function element_name(what, keys, depth)
  local name = what
  for i = 1, depth do name = name .. "." .. tostring(keys[i]) end
  return name
end

-- check.same below at the element keys[1..depth] of what: the message is
-- made only when it is raised (formatting every element's took most of a
-- comparison of a surrogate's 20 000 draws).
local function same_at(a, b, what, keys, depth)
  if type(a) == "number" and type(b) == "number" then
    if not (a == b or (a ~= a and b ~= b)) then
      error(string.format("%s: %.17g ~= %.17g", element_name(what, keys, depth), a, b), 0)
    end
  elseif type(a) == "table" and type(b) == "table" then
    for k, v in pairs(a) do
      keys[depth + 1] = k
      same_at(v, b[k], what, keys, depth + 1)
    end
    for k in pairs(b) do
      keys[depth + 1] = k
      if a[k] == nil then error(element_name(what, keys, depth + 1) .. " only in the second", 0) end
    end
  elseif a ~= b then
    error(string.format("%s: %s ~= %s", element_name(what, keys, depth), tostring(a),
                        tostring(b)), 0)
  end
end

-- a and b equal, or an error naming what: numbers bit for bit (NaN as
-- NaN), tables key by key.
function check.same(a, b, what)
  same_at(a, b, what, {}, 0)
end

-- Every query a result of store = "moments" answers, by name, as one
-- table.
function check.moment_queries(r)
  local q = { tostring = tostring(r), kind = r.kind, status = r.status, samples = r.samples,
              done = r.done, warning = r.warning, outputs = r:outputs(), inputs = r:inputs(),
              failures = r:failures() }
  for _, name in ipairs(r:outputs()) do
    local times = r:times()
    local at = #times > 1 and times[#times // 2] or nil
    q[name] = { mean = { r:mean(name, at) }, var = { r:var(name, at) }, std = { r:std(name, at) },
                min = r:min(name, at), max = r:max(name, at),
                mean_all = at and { r:mean(name) } or nil, std_all = at and { r:std(name) } or nil }
  end
  return q
end

-- Every query of result r, by name, as one table (its CSV exports written
-- to path .. ".csv" and path .. ".samples.csv", read back). A surrogate's
-- probability is drawn 10^4 times with 5 refits: the default 10^5 and 200
-- took most of the queries' time, and an answer that two results share
-- (its draws and resamplings from the run's seed) is compared; it is not
-- refined (refine = 0): a loaded result has no model to run, and the
-- answers of the surrogate itself are compared.
function check.queries(r, path)
  local q = { tostring = tostring(r), kind = r.kind, method = r.method, status = r.status,
              samples = r.samples, done = r.done, nterms = r.nterms, cond = r.cond,
              warning = r.warning, outputs = r:outputs(), metrics = r:metrics(),
              inputs = r:inputs(), failures = r:failures(), points = r:points() }
  local surrogate = r.kind ~= "montecarlo"
  for _, name in ipairs(r:outputs()) do
    local times = r:times()
    local t = times[math.max(1, #times // 2)]
    local series = #times > 0 and name ~= "y" or #r:metrics() == 0
    local at = series and t or nil
    local entry = { mean = { r:mean(name, at) }, var = { r:var(name, at) }, std = { r:std(name, at) },
                    mean_all = series and r:mean(name) or nil,
                    quantile = { r:quantile(name, { 0.1, 0.5, 0.9 }, at) },
                    probability = { r:probability(name, ">", r:mean(name, at), at,
                                                  { draws = 10000, bootstrap = 5, refine = 0 }) },
                    pdf = r:pdf(name, at, { points = 16 }),
                    sample = r:sample(name, at) }
    if surrogate then
      entry.sobol = r:sobol(name, at)
      entry.loo = r:loo(name, at)
      entry.coefficients = r.nterms and r:coefficients(name, at) or nil
    end
    q[name] = entry
  end
  if surrogate then
    local inputs = r:inputs()
    local x = {}
    for k = 1, #inputs do x[k] = 0.1 * k end
    q.eval = r:eval(x)
    q.terms = r.nterms and r:terms() or nil
  end
  r:write_csv(path .. ".csv")
  r:write_samples(path .. ".samples.csv")
  q.csv, q.samples_csv = check.read(path .. ".csv"), check.read(path .. ".samples.csv")
  return q
end

return check
