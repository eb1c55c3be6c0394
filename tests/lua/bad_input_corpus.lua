-- bad_input_corpus.lua - a corpus of bad inputs across the API, one line a
-- case: bad(fn, field, given, f, args...) calls f(args...) and asserts
-- that it raises an error whose message names the function (fn), the field
-- or argument at fault (field) and the value given (given), as the user
-- typed it. After the corpus, what was made before it still works.
local count, failures = 0, {}

local function bad(fn, field, given, f, ...)
  count = count + 1
  local ok, msg = pcall(f, ...)
  local problem
  if ok then
    problem = "accepted"
  elseif type(msg) ~= "string" then
    problem = "raised a " .. type(msg)
  else
    for _, want in ipairs { fn, field, given } do
      if not msg:find(want, 1, true) then
        problem = string.format("lacks %q: %s", want, msg)
        break
      end
    end
    if not problem and msg:find("'?'", 1, true) then problem = "says '?': " .. msg end
  end
  if problem then
    failures[#failures + 1] = string.format("case %d (%s %s): %s", count, fn, field, problem)
  end
end

local P, C, D, S = uq.plant, uq.controller, uq.disturbance, uq.surrogate
local Q = P.quadrotor
local nan, inf = 0 / 0, math.huge

-- ---- random inputs ------------------------------------------------------
bad("uq.normal", "sigma", "got 0", uq.normal, 0, 0)
bad("uq.normal", "sigma", "got -1", uq.normal, 0, -1)
bad("uq.normal", "sigma", "got inf", uq.normal, 0, inf)
bad("uq.normal", "mu", "got nan", uq.normal, nan, 1)
bad("uq.normal", "mu", "got -inf", uq.normal, -inf, 1)
bad("uq.normal", "mu", "got string", uq.normal, "zero", 1)
bad("uq.normal", "name", "got U+000D at byte 2", uq.normal, 0, 1, "a\rb")
bad("uq.lognormal", "name", "got an invalid byte 0xed at byte 1", uq.lognormal, 0, 1, "\xed\xa0\x80")
bad("uq.weibull", "name", "got 100", uq.weibull, 2, 1, ("w"):rep(100))
bad("uq.truncnormal", "name", "got U+0085", uq.truncnormal, 0, 1, -1, 1, "\u{85}")
bad("uq.empirical", "values", "got key [5] after a hole at [3]", uq.empirical, { 1, 2, [5] = 3 })
bad("uq.empirical", "values", "got key 'name'", uq.empirical, { 1, 2, 3, name = "x" })
bad("uq.gamma", "k, theta", "got 2, 1e-200", uq.gamma, 2, 1e-200)
bad("uq.weibull", "k, lambda", "got 1e+200, 1", uq.weibull, 1e200, 1)
bad("uq.beta", "alpha, beta", "got 1e+150, 1e+150", uq.beta, 1e150, 1e150)
bad("uq.truncnormal", "mu, sigma, lo, hi", "got 0, 1, 1e+200, 1e+201", uq.truncnormal, 0, 1,
    1e200, 1e201)
bad("uq.normal", "sigma", "got no value", uq.normal, 0)
bad("uq.normal", "mu", "got 1e+308", uq.normal, 1e308, 1e308)
bad("uq.normal", "name", "got table", uq.normal, 0, 1, {})
bad("uq.normal", "name", "a\\0", uq.normal, 0, 1, "a\0b")
bad("uq.normal", "expected", "got 4 arguments", uq.normal, 0, 1, "x", {})
bad("uq.uniform", "b", "got 1", uq.uniform, 2, 1)
bad("uq.uniform", "b", "got 2", uq.uniform, 2, 2)
bad("uq.uniform", "a", "got nan", uq.uniform, nan, 1)
bad("uq.uniform", "b", "got inf", uq.uniform, 0, inf)
bad("uq.uniform", "b", "1e+308", uq.uniform, -1e308, 1e308)
bad("uq.uniform", "a", "got boolean", uq.uniform, true, 1)
bad("uq.uniform", "expected", "got 4 arguments", uq.uniform, 0, 1, "u", 5)
bad("uq.lognormal", "sigma_log", "got 0", uq.lognormal, 0, 0)
bad("uq.lognormal", "sigma_log", "got -2", uq.lognormal, 0, -2)
bad("uq.lognormal", "mu_log", "got nan", uq.lognormal, nan, 1)
bad("uq.lognormal", "mu_log", "got 1000", uq.lognormal, 1000, 1)
bad("uq.lognormal", "sigma_log", "got 0 and 100", uq.lognormal, 0, 100)
bad("uq.lognormal", "mu_log", "got function", uq.lognormal, print, 1)

-- ---- the quadrotor's parameters -------------------------------------------
bad("quadrotor", "mass", "got 0", Q, { mass = 0 })
bad("quadrotor", "mass", "got -1", Q, { mass = -1 })
bad("quadrotor", "mass", "got 100000", Q, { mass = 1e5 })
bad("quadrotor", "mass", "got nan", Q, { mass = nan })
bad("quadrotor", "mass", "got inf", Q, { mass = inf })
bad("quadrotor", "mass", "got string", Q, { mass = "heavy" })
bad("quadrotor", "mass", "got table", Q, { mass = { 1 } })
bad("quadrotor", "mass", "got boolean", Q, { mass = true })
bad("quadrotor", "g", "got -9.81", Q, { g = -9.81 })
bad("quadrotor", "g", "got 101", Q, { g = 101 })
bad("quadrotor", "arm_length", "got 0", Q, { arm_length = 0 })
bad("quadrotor", "inertia", "got 2", Q, { inertia = { 1, 2 } })
bad("quadrotor", "inertia", "got 4", Q, { inertia = { 1, 2, 3, 4 } })
bad("quadrotor", "inertia[2]", "got 0", Q, { inertia = { 1, 0, 1 } })
bad("quadrotor", "inertia[3]", "got string", Q, { inertia = { 1, 1, "x" } })
bad("quadrotor", "inertia", "got number", Q, { inertia = 1 })
bad("quadrotor", "rotor_inertia", "got -1", Q, { rotor_inertia = -1 })
bad("quadrotor", "k_f", "got 0", Q, { k_f = 0 })
bad("quadrotor", "k_tau", "got -1e-07", Q, { k_tau = -1e-7 })
bad("quadrotor", "tau_rotor", "got 0", Q, { tau_rotor = 0 })
bad("quadrotor", "k_w", "got 1000", Q, { k_w = 1000 })
bad("quadrotor", "w_max", "got 0", Q, { w_max = 0 })
bad("quadrotor", "position[1]", "got 1e+07", Q, { position = { 1e7, 0, 0 } })
bad("quadrotor", "velocity", "got 2", Q, { velocity = { 0, 0 } })
bad("quadrotor", "attitude[2]", "got 181", Q, { attitude = { 0, 181, 0 } })
bad("quadrotor", "body_rates[3]", "got nan", Q, { body_rates = { 0, 0, nan } })
bad("quadrotor", "rotor_speeds[4]", "got -2", Q, { rotor_speeds = { 0, 0, 0, -2 } })
bad("quadrotor", "rotor_speeds", "got 3", Q, { rotor_speeds = { 0, 0, 0 } })
bad("quadrotor", "gyroscopic", "'sometimes'", Q, { gyroscopic = "sometimes" })
bad("quadrotor", "gyroscopic", "got number", Q, { gyroscopic = 1 })
bad("quadrotor", "rotors", "'instant'", Q, { rotors = "instant" })
bad("quadrotor", "rotor_drag", "got -0.1", Q, { rotor_drag = -0.1 })
bad("quadrotor", "flapping_height", "got 11", Q, { flapping_height = 11 })
bad("quadrotor", "body_drag", "got 1001", Q, { body_drag = 1001 })
bad("quadrotor", "massa", "did you mean 'mass'", Q, { massa = 1 })
bad("quadrotor", "parameter name", "got \"mass\\0...\"", Q, { ["mass\0x"] = 1 })
bad("quadrotor", "preset", "'ardrone3'", Q, { preset = "ardrone3" })
bad("quadrotor", "preset", "no preset '2'", Q, { preset = 2 })
bad("quadrotor", "parameters", "got number", Q, 5)
bad("quadrotor", "parameters", "got string", Q, "mass=1")
bad("quadrotor", "named by strings", "got the number key [1]", Q, { 1 })

-- ---- controllers ------------------------------------------------------------
bad("mpc", "horizon", "got 0", C.mpc, { horizon = 0 })
bad("mpc", "horizon", "got 201", C.mpc, { horizon = 201 })
bad("mpc", "horizon", "got 2.5", C.mpc, { horizon = 2.5 })
bad("mpc", "horizon", "got 4.611686018427388e+18", C.mpc, { horizon = 2 ^ 62 })
bad("mpc", "horizon", "got a random input", C.mpc, { horizon = uq.normal(20, 1) })
bad("mpc", "period", "got 0", C.mpc, { period = 0 })
bad("mpc", "period", "got 11", C.mpc, { period = 11 })
bad("mpc", "phi_max", "got 90", C.mpc, { phi_max = 90 })
bad("mpc", "phi_max", "got -5", C.mpc, { phi_max = -5 })
bad("mpc", "f_max_ratio", "got 1.5", C.mpc, { f_max_ratio = 1.5 })
bad("mpc", "f_min_ratio", "got 1", C.mpc, { f_min_ratio = 1 })
bad("mpc", "yaw", "got 200", C.mpc, { yaw = 200 })
bad("mpc", "kp_attitude[1]", "got -1", C.mpc, { kp_attitude = { -1, 1, 1 } })
bad("mpc", "kd_attitude", "got 1", C.mpc, { kd_attitude = { 1 } })
bad("mpc", "q_position[2]", "got 0", C.mpc, { q_position = { 1, 0, 1 } })
bad("mpc", "q_velocity[3]", "got inf", C.mpc, { q_velocity = { 1, 1, inf } })
bad("mpc", "r_thrust[1]", "got 0", C.mpc, { r_thrust = { 0, 1, 1 } })
bad("mpc", "faces", "got 2", C.mpc, { faces = 2 })
bad("mpc", "faces", "got 65", C.mpc, { faces = 65 })
bad("mpc", "horizn", "did you mean 'horizon'", C.mpc, { horizn = 10 })
bad("pid", "kp_position[3]", "got -3", C.pid, { kp_position = { 1, 1, -3 } })
bad("pid", "kp_velocity", "got 4", C.pid, { kp_velocity = { 1, 1, 1, 1 } })
bad("pid", "ki_velocity[1]", "got 10001", C.pid, { ki_velocity = { 10001, 1, 1 } })
bad("pid", "period", "got nan", C.pid, { period = nan })
bad("pid", "phi_max", "got string", C.pid, { phi_max = "30" .. "deg" })
bad("openloop", "speed[1]", "got -1", C.openloop, { speed = { -1, 0, 0, 0 } })
bad("openloop", "speed", "got 5", C.openloop, { speed = { 1, 1, 1, 1, 1 } })
bad("openloop", "schedule[1]", "got 4", C.openloop, { schedule = { { 0, 1, 1, 1 } } })
bad("openloop", "schedule[1][2]", "got -5", C.openloop, { schedule = { { 0, -5, 0, 0, 0 } } })
-- (the instance checks what the schema cannot say, before the run)
bad("openloop", "schedule[2]", "got 0.5 s", uq.simulate, { plant = Q {}, duration = 1,
    controller = C.openloop { schedule = { { 1, 0, 0, 0, 0 }, { 0.5, 0, 0, 0, 0 } } } })
bad("openloop", "schedule[1]", "got number", C.openloop, { schedule = { 5 } })
bad("openloop", "schedule[1][2]", "got a random input", C.openloop,
    { schedule = { { 0, uq.normal(300, 1), 0, 0, 0 } } })

-- ---- disturbances -----------------------------------------------------------
bad("sine_gust", "amplitude[1]", "got 20000", D.sine_gust, { amplitude = { 2e4, 0, 0 } })
bad("sine_gust", "amplitude", "got 2", D.sine_gust, { amplitude = { 0, 0 } })
bad("sine_gust", "frequency[2]", "got -1", D.sine_gust, { frequency = { 1, -1, 1 } })
bad("sine_gust", "acts_on", "'moment'", D.sine_gust, { acts_on = "moment" })
bad("sine_gust", "acts_on", "got a random input", D.sine_gust, { acts_on = uq.normal(0, 1) })
bad("wind", "velocity[3]", "got 101", D.wind, { velocity = { 0, 0, 101 } })
bad("wind", "start", "got -1", D.wind, { start = -1 })
bad("one_cosine", "amplitude", "got 101", D.one_cosine, { amplitude = 101 })
bad("one_cosine", "duration", "got 0", D.one_cosine, { duration = 0 })
bad("one_cosine", "shape", "'square'", D.one_cosine, { shape = "square" })
bad("one_cosine", "direction", "got {0, 0, 0}", uq.simulate, { plant = Q {}, duration = 2,
    controller = C.openloop {}, disturbance = D.one_cosine { direction = { 0, 0, 0 } } })
bad("dryden", "sigma[1]", "got -1", D.dryden, { sigma = { -1, 1, 1 } })
bad("dryden", "length[2]", "got 0", D.dryden, { length = { 1, 0, 1 } })
bad("dryden", "speed", "got 0", D.dryden, { speed = 0 })
bad("dryden", "realisation", "'white'", D.dryden, { realisation = "white" })
bad("dryden", "modes", "got 17", D.dryden, { modes = 17 })
bad("dryden", "xi", "got 97", D.dryden, { xi = (function()
  local t = {}
  for i = 1, 97 do t[i] = 0 end
  return t
end)() })

-- ---- surrogate methods ------------------------------------------------------
bad("lars", "max_order", "got 0", S.lars, { max_order = 0 })
bad("lars", "min_order", "got -1", S.lars, { min_order = -1 })
bad("lars", "q", "got 0", S.lars, { q = 0 })
bad("lars", "q", "got 1.5", S.lars, { q = 1.5 })
bad("lars", "series", "'time'", S.lars, { series = "time" })
bad("lars", "transform", "'normal'", S.lars, { transform = "normal" })
bad("omp", "compression", "got -1", S.omp, { compression = -1 })
bad("omp", "interaction", "got -2", S.omp, { interaction = -2 })
bad("ols", "max_orde", "did you mean 'max_order'", S.ols, { max_orde = 3 })
bad("uq.pce", "lars: max_order", "order 30 in 12 dimensions", uq.pce, function(...) return 1 end,
    (function()
      local list = {}
      for i = 1, 12 do list[i] = uq.normal(0, 1, "x" .. i) end
      return list
    end)(), { method = "lars", max_order = 30, samples = 30 })
bad("pce_regression", "order", "got 31", S.pce_regression, { order = 31 })
bad("pce_regression", "truncation", "got 0", S.pce_regression, { truncation = 0 })

-- ---- scenarios --------------------------------------------------------------
local plant, pid, mpc = Q {}, C.pid {}, C.mpc {}
local way = { { 0, 0, 0 }, { 0, 0, 1 } }
bad("scenario", "settings", "got no value", uq.scenario)
bad("scenario", "settings", "got number", uq.scenario, 3)
bad("scenario", "plant", "got nil", uq.scenario, { controller = pid, duration = 1 })
bad("scenario", "plant", "got table", uq.scenario, { plant = {}, controller = pid, duration = 1 })
bad("scenario", "controller", "got string", uq.scenario, { plant = plant, controller = "mpc",
                                                          duration = 1 })
bad("scenario", "controller", "got plant", uq.scenario, { plant = plant, controller = plant,
                                                           duration = 1 })
bad("scenario", "disturbance", "got number", uq.scenario, { plant = plant, controller = pid,
                                                           waypoints = way, speed = 1,
                                                           disturbance = 7 })
bad("scenario", "disturbance[2]", "got boolean", uq.scenario,
    { plant = plant, controller = pid, waypoints = way, speed = 1,
      disturbance = { D.wind {}, true } })
bad("scenario", "duration", "got 0", uq.scenario, { plant = plant, controller = C.openloop {},
                                                   duration = 0 })
bad("scenario", "duration", "got -1", uq.scenario, { plant = plant, controller = C.openloop {},
                                                    duration = -1 })
bad("scenario", "duration", "got 2e+06", uq.scenario, { plant = plant,
                                                         controller = C.openloop {},
                                                         duration = 2e6 })
bad("scenario", "dt", "got 0", uq.scenario, { plant = plant, controller = C.openloop {},
                                             duration = 1, dt = 0 })
bad("scenario", "dt", "got 2", uq.scenario, { plant = plant, controller = C.openloop {},
                                             duration = 1, dt = 2 })
bad("scenario", "dt", "got nan", uq.scenario, { plant = plant, controller = C.openloop {},
                                               duration = 1, dt = nan })
bad("scenario", "speed", "got 0", uq.scenario, { plant = plant, controller = pid,
                                                waypoints = way, speed = 0 })
bad("scenario", "speed", "got -1", uq.scenario, { plant = plant, controller = pid,
                                                 waypoints = way, speed = -1 })
bad("scenario", "speed", "got 1e-300", uq.scenario, { plant = plant, controller = pid,
                                                     waypoints = way, speed = 1e-300 })
bad("scenario", "waypoints[2]", "got a table of 2 values", uq.scenario, { plant = plant, controller = pid,
                                                       waypoints = { { 0, 0, 0 }, { 1, 1 } },
                                                       speed = 1 })
bad("scenario", "waypoints[1][3]", "got string", uq.scenario,
    { plant = plant, controller = pid, waypoints = { { 0, 0, "z" } }, speed = 1 })
bad("scenario", "waypoints[2][1]", "got nan", uq.scenario,
    { plant = plant, controller = pid, waypoints = { { 0, 0, 0 }, { nan, 0, 0 } }, speed = 1 })
bad("scenario", "waypoints", "got number", uq.scenario, { plant = plant, controller = pid,
                                                         waypoints = 4, speed = 1 })
bad("scenario", "durration", "did you mean 'duration'", uq.scenario,
    { plant = plant, controller = C.openloop {}, durration = 1 })
bad("simulate", "duration", "got string", uq.simulate, { plant = plant,
                                                        controller = C.openloop {},
                                                        duration = "long" })

-- ---- runs -------------------------------------------------------------------
local s = uq.scenario { plant = plant, controller = pid, waypoints = way, speed = 1 }
local run = s:run()
bad("run:sample", "index", "got 0", run.sample, run, 0)
bad("run:sample", "index", "got 100000", run.sample, run, 100000)
bad("run:sample", "index", "got 4611686018427387904", run.sample, run, 2 ^ 62)
bad("run:sample", "index", "got 1.5", run.sample, run, 1.5)
bad("run:sample", "index", "got string", run.sample, run, "first")
bad("run:sample", "run", "got number", run.sample, 5, 1)
bad("run:series", "rzz", "did you mean 'rz'", run.series, run, "rzz")
bad("run:series", "name", "got no value", run.series, run)
bad("run:write_csv", "path", "got no value", run.write_csv, run)
bad("run:write_csv", "path", "a\\0", run.write_csv, run, "a\0b.csv")
bad("run:write_csv", "columns", "got string", run.write_csv, run, "x.csv", "rz")
bad("run:write_csv", "columns[1]", "did you mean 'rz'", run.write_csv, run, "x.csv", { "rzz" })
bad("run:write_csv", "options", "got number", run.write_csv, run, "x.csv", nil, 1)
bad("run:write_csv", "no option 'unit'", "(options: units)", run.write_csv, run, "x.csv", nil,
    { unit = true })
bad("run:write_csv", "/nonexistent/dir/x.csv", "No such file", run.write_csv, run,
    "/nonexistent/dir/x.csv")
bad("run", "cannot set", "status", function() run.status = "completed" end)

-- ---- ensembles --------------------------------------------------------------
local xi = uq.normal(0, 1, "xi")
local g = uq.scenario { plant = plant, controller = pid, waypoints = way, speed = 1,
                        disturbance = D.sine_gust { amplitude = { 0.2 + 0.1 * xi, 0, 0 } } }
bad("scenario:montecarlo", "samples", "got 1", g.montecarlo, g, { samples = 1 })
bad("scenario:montecarlo", "samples", "got 0", g.montecarlo, g, { samples = 0 })
bad("scenario:montecarlo", "samples", "got 2.5", g.montecarlo, g, { samples = 2.5 })
bad("scenario:montecarlo", "samples", "got 1e+09", g.montecarlo, g, { samples = 1e9 })
bad("scenario:montecarlo", "samples", "got inf", g.montecarlo, g, { samples = inf })
bad("scenario:montecarlo", "design", "got 'tensor'", g.montecarlo, g, { design = "tensor" })
bad("scenario:montecarlo", "design", "did you mean 'lhs'", g.montecarlo, g, { design = "lsh" })
bad("scenario:montecarlo", "threads", "got -1", g.montecarlo, g, { threads = -1 })
bad("scenario:montecarlo", "seed", "got -1", g.montecarlo, g, { seed = -1 })
bad("scenario:montecarlo", "outputs[1]", "did you mean 'rz'", g.montecarlo, g,
    { samples = 2, outputs = { "rzz" } })
bad("scenario:montecarlo", "outputs", "got string", g.montecarlo, g, { samples = 2,
                                                                     outputs = "rz" })
bad("scenario:montecarlo", "sample", "did you mean 'samples'", g.montecarlo, g, { sample = 4 })
bad("scenario:montecarlo", "options", "got number", g.montecarlo, g, 100)
bad("scenario:montecarlo", "expected", "got 2 arguments", g.montecarlo, g, {}, {})
bad("scenario:pce", "order", "got -1", g.pce, g, { order = -1 })
bad("scenario:pce", "order", "got 1.5", g.pce, g, { order = 1.5 })
bad("scenario:pce", "level", "got 31", g.pce, g, { design = "tensor", level = 31 })
bad("scenario:pce", "truncation", "got 1.5", g.pce, g, { truncation = 1.5 })
bad("scenario:pce", "samples", "got 1", g.pce, g, { order = 2, samples = 1 })
bad("scenario:pce", "ordr", "did you mean 'order'", g.pce, g, { ordr = 2 })
bad("scenario:pce", "design", "got 'mcmc'", g.pce, g, { design = "mcmc" })
bad("scenario:surrogate", "method", "'larss'", g.surrogate, g, { method = "larss" })
bad("scenario:surrogate", "method", "got number", g.surrogate, g, { method = 3 })
bad("scenario:surrogate", "max_order", "got 0", g.surrogate, g, { method = "lars",
                                                                 max_order = 0 })
bad("scenario:surrogate", "design", "got 'mc'", g.surrogate, g, { method = "pce_projection",
                                                                 design = "mc" })
bad("scenario:pce", "no random inputs", "mass = uq.normal", s.pce, s, {})
bad("quadrotor", "mass", "got 0", function() return Q { mass = uq.uniform(-1, 1) } end)

-- ---- functions --------------------------------------------------------------
local f = function(x) return x end
bad("uq.pce", "f", "got number", uq.pce, 1, { xi })
bad("uq.pce", "inputs", "got number", uq.pce, f, 3)
bad("uq.pce", "inputs[1]", "got number", uq.pce, f, { 1 })
bad("uq.pce", "inputs[2]", "listed twice", uq.pce, f, { xi, xi })
bad("uq.pce", "'a'", "inputs 1 and 2", uq.pce, f, { uq.uniform(0, 1, "a"), uq.uniform(0, 1, "a") })
bad("uq.pce", "options", "got string", uq.pce, f, { xi }, "order=2")
bad("uq.pce", "order", "got 1.5", uq.pce, f, { xi }, { order = 1.5 })
bad("uq.pce", "f failed at the nominal point", "boom", uq.pce, function() error("boom") end,
    { xi })
bad("uq.pce", "f", "got string", uq.pce, function() return "one" end, { xi })
bad("uq.pce", "f returned", "nan", uq.pce, function() return 0 / 0 end, { xi })
bad("uq.pce", "f returned", "inf", uq.pce, function() return { 1, inf } end, { xi })
bad("uq.pce", "expected", "got 4 arguments", uq.pce, f, { xi }, {}, {})
bad("uq.montecarlo", "inputs", "got none", uq.montecarlo, f, {})
bad("uq.montecarlo", "samples", "got 1", uq.montecarlo, f, { xi }, { samples = 1 })
bad("uq.montecarlo", "design", "got 'smolyak'", uq.montecarlo, f, { xi }, { design = "smolyak" })

bad("uq.fit", "settings", "got number", uq.fit, 1)
bad("uq.fit", "inputs", "got nil", uq.fit, { x = { { 1 } }, y = { 1 } })
bad("uq.fit", "x", "got boolean", uq.fit, { inputs = { xi }, x = true, y = { 1 } })
bad("uq.fit", "y", "expected 2 values (one per row of x), got 1", uq.fit,
    { inputs = { xi }, x = { { 1 }, { 2 } }, y = { 1 } })
bad("uq.fit", "x[2][1]", "got string", uq.fit, { inputs = { xi }, x = { { 1 }, { "a" } },
                                                y = { 1, 2 } })
bad("uq.fit", "x[1].u", "expected a value in [0, 1], got 3", uq.fit,
    { inputs = { uq.uniform(0, 1, "u") }, x = { { u = 3 } }, y = { 1 } })
bad("uq.fit", "y[2]", "got nan", uq.fit, { inputs = { xi }, x = { { 1 }, { 2 } },
                                           y = { 1, 0 / 0 } })
bad("uq.fit", "x", "cannot read '/nonexistent/data.csv'", uq.fit,
    { inputs = { xi }, x = "/nonexistent/data.csv" })
bad("uq.fit", "method", "'pce_projection' fits by quadrature", uq.fit,
    { inputs = { xi }, x = { { 1 }, { 2 }, { 3 } }, y = { 1, 2, 3 }, method = "pce_projection" })

-- ---- results ----------------------------------------------------------------
local mc = g:montecarlo { samples = 6, outputs = { "rz" } }
local p = uq.pce(function(a, b) return a + b * b end, { uq.normal(0, 1, "a"),
                                                       uq.uniform(0, 1, "b") }, { order = 2 })
bad("mean", "rzz", "did you mean 'rz'", mc.mean, mc, "rzz")
bad("mean", "name", "got no value", mc.mean, mc)
bad("mean", "name", "got table", mc.mean, mc, {})
bad("mean", "t", "got string", mc.mean, mc, "rz", "end")
bad("mean", "t", "got 99", mc.mean, mc, "rz", 99)
bad("mean", "result", "got number", mc.mean, 1, "rz")
bad("std", "t", "got -1", mc.std, mc, "rz", -1)
bad("quantile", "q", "got 1.5", mc.quantile, mc, "rmse_x", 1.5)
bad("quantile", "q", "got no value", mc.quantile, mc, "rmse_x")
bad("quantile", "q", "got nan", mc.quantile, mc, "rmse_x", nan)
bad("sobol", "no surrogate", "Monte Carlo", mc.sobol, mc, "rz", 1)
bad("sobol", "yy", "did you mean 'y'", p.sobol, p, "yy")
bad("eval", "x", "got number", p.eval, p, 0)
bad("eval", "x", "got a table of 3", p.eval, p, { 0, 0, 0 })
bad("eval", "x[2]", "got string", p.eval, p, { 0, "b" })
bad("eval", "x.b", "expected a value in [0, 1], got 2", p.eval, p, { a = 0, b = 2 })
bad("eval", "x.b", "got nil", p.eval, p, { a = 0 })
bad("eval", "no input 'c'", "r:inputs()", p.eval, p, { a = 0, b = 0.5, c = 1 })
bad("eval", "points[2]", "got number", p.eval, p, { { a = 0, b = 0.5 }, 3 })
bad("eval", "points[2].a", "got string", p.eval, p, { { a = 0, b = 0.5 }, { a = "x", b = 0 } })
bad("eval", "outputs[1]", "no output 'yy'", p.eval, p, { 0, 0 }, { outputs = { "yy" } })
bad("eval", "no option 'output' (did you mean 'outputs'?)", "(options: outputs, t, variance)", p.eval, p,
    { 0, 0 }, { output = "y" })
bad("sample", "rzz", "did you mean 'rz'", mc.sample, mc, "rzz")
bad("write_csv", "path", "got no value", mc.write_csv, mc)
bad("write_csv", "names[1]", "did you mean 'rz'", mc.write_csv, mc, "m.csv", { "rzz" })
bad("write_csv", "options", "got boolean", mc.write_csv, mc, "m.csv", nil, true)
bad("write_samples", "path", "a\\0", mc.write_samples, mc, "a\0.csv")
bad("refit", "method", "'lars2'", mc.refit, mc, { method = "lars2" })
bad("refit", "options", "got number", mc.refit, mc, 2)
bad("refit", "max_order", "got 0", mc.refit, mc, { method = "lars", max_order = 0 })
bad("enrich", "samples", "got 0", mc.enrich, mc, { samples = 0 })
bad("enrich", "samples", "not given", mc.enrich, mc, {})
bad("enrich", "samples", "got 2.5", mc.enrich, mc, { samples = 2.5 })
bad("result", "cannot set", "kind", function() mc.kind = "pce" end)
bad("result", "no field or method", "'meen'", function() return mc.meen end)

-- a result whose every sample failed: its queries refuse or give NaN
local off = D.define { name = "off_nominal", params = { { name = "x", default = 0 } },
  force = function(_, _, q) if q.x ~= 0 then error("off nominal") end return 0, 0, 0 end }
local none = uq.scenario { plant = plant, controller = C.openloop {}, duration = 0.02,
                           disturbance = off { x = uq.normal(0, 1) } }
  :montecarlo { samples = 3, outputs = { "rz" } }
assert(none.done == 0 and none:mean("rz", 0.01) ~= none:mean("rz", 0.01), "NaN, not 0")
bad("quantile", "samples", "none done", none.quantile, none, "rz", 0.5, 0.01)
bad("uq.plot.tunnel", "result", "got none of its 3", uq.plot.tunnel, { result = none,
                                                                      output = "rz" })
bad("refit", "samples", "got none of 3", none.refit, none, {})

-- ---- plots ------------------------------------------------------------------
bad("uq.plot.tunnel", "result", "got nil", uq.plot.tunnel, { output = "rz" })
bad("uq.plot.tunnel", "output", "did you mean 'rz'", uq.plot.tunnel, { result = mc,
                                                                      output = "rzz" })
bad("uq.plot.tunnel", "sigmas[1]", "got -1", uq.plot.tunnel, { result = mc, output = "rz",
                                                              sigmas = { -1 } })
bad("uq.plot.tunnel", "file", "'plot.doc'", uq.plot.tunnel, { result = mc, output = "rz",
                                                             file = "plot.doc" })
bad("uq.plot.tunnel", "csv", "got 't.svg' for both", uq.plot.tunnel, { result = mc, output = "rz",
                                                      file = "t.svg", csv = "t.svg" })
bad("uq.plot.histogram", "bins", "got 0", uq.plot.histogram, { result = mc,
                                                              output = "rmse_x", bins = 0 })
bad("uq.plot.histogram", "output", "got nil", uq.plot.histogram, { result = mc })
local ps = uq.pce(function(a, b) return { a, b } end, { uq.normal(0, 1, "a"),
                                                      uq.uniform(0, 1, "b") }, { order = 1 })
bad("uq.plot.sobol", "index", "'second'", uq.plot.sobol, { result = ps, output = "y",
                                                          index = "second" })
bad("uq.plot.moments", "outputs", "got string", uq.plot.moments, { result = mc,
                                                                  outputs = "rz" })

-- ---- Lua models and plugins ----------------------------------------------
bad("uq.disturbance.define", "definition", "got no value", D.define)
bad("uq.disturbance.define", "name", "got nil", D.define, { force = f })
bad("uq.disturbance.define", "name", "got number", D.define, { name = 5, force = f })
bad("uq.disturbance.define", "force", "got string", D.define, { name = "g1", force = "f" })
bad("uq.disturbance.define", "params[1]", "got number", D.define, { name = "g2", force = f,
                                                                    params = { 1 } })
bad("uq.disturbance.define", "name", "'wind'", D.define, { name = "wind", force = f })
bad("uq.disturbance.define", "name", "'define'", D.define, { name = "define", force = f })
bad("uq.disturbance.define", "parameter name 'preset'", "is reserved", D.define,
    { name = "g3", force = f, params = { { name = "preset", default = 0 } } })
bad("uq.load_plugin", "path", "got no value", uq.load_plugin)
bad("uq.load_plugin", "no plugin", "'nonexistent_plugin.so'", uq.load_plugin, "nonexistent_plugin")
bad("uq.quiet", "flag", "got string", uq.quiet, "yes")

-- ---- arguments beyond what a function takes -------------------------------
local pl = uq.pce(function(a, b) return { a, b } end, { uq.normal(0, 1, "a"),
                                                      uq.uniform(0, 1, "b") }, { order = 1 })
bad("uq.components", "expected ()", "got 1 argument", uq.components, "plant")
bad("uq.plugins", "expected ()", "got 1 argument", uq.plugins, true)
bad("uq.clock", "expected ()", "got 2 arguments", uq.clock, 1, 2)
bad("uq.blas_threads", "expected ()", "got 1 argument", uq.blas_threads, 4)
bad("uq.help", "expected ([x])", "got 2 arguments", uq.help, uq.normal, "more")
bad("uq.quiet", "expected ([flag])", "got 2 arguments", uq.quiet, true, false)
bad("uq.load_plugin", "expected (path or name)", "got 2 arguments", uq.load_plugin, "a", "b")
bad("uq.scenario", "expected { settings }", "got 2 arguments", uq.scenario, {}, {})
bad("uq.simulate", "expected { settings }", "got 2 arguments", uq.simulate, {}, 1)
bad("quadrotor", "expected { parameters }", "got 2 arguments", Q, {}, { mass = 1 })
bad("mpc", "expected { parameters }", "got 2 arguments", C.mpc, {}, 5)
bad("lars", "expected { parameters }", "got 3 arguments", S.lars, {}, 1, 2)
bad("scenario:run", "expected ()", "got 1 argument", s.run, s, 1)
bad("scenario:inputs", "expected ()", "got 1 argument", g.inputs, g, "all")
bad("run:times", "expected ()", "got 1 argument", run.times, run, 1)
bad("run:series", "expected (name)", "got 2 arguments", run.series, run, "rz", 1)
bad("run:sample", "expected (i)", "got 2 arguments", run.sample, run, 1, 2)
bad("run:final", "expected ()", "got 1 argument", run.final, run, {})
bad("run:channels", "expected ()", "got 1 argument", run.channels, run, 1)
bad("run:metrics", "expected ()", "got 1 argument", run.metrics, run, 1)
bad("run:write_csv", "expected (path [, columns [, options]])", "got 4 arguments",
    run.write_csv, run, "x.csv", nil, {}, 1)
bad("mean", "expected (name [, t])", "got 3 arguments", mc.mean, mc, "rz", 1, 2)
bad("eval", "expected (x or points [, options])", "got 3 arguments", p.eval, p,
    { 0, 0 }, {}, 1)
bad("coefficients", "expected (name [, t])", "got 3 arguments", pl.coefficients, pl, "y", 1, 2)
bad("terms", "expected ([name [, t]])", "got 3 arguments", pl.terms, pl, "y", 1, 2)
bad("times", "expected ()", "got 1 argument", mc.times, mc, 1)
bad("outputs", "expected ()", "got 1 argument", mc.outputs, mc, 1)
bad("metrics", "expected ()", "got 1 argument", mc.metrics, mc, 1)
bad("inputs", "expected ()", "got 1 argument", mc.inputs, mc, 1)
bad("points", "expected ()", "got 1 argument", mc.points, mc, 1)
bad("failures", "expected ()", "got 1 argument", mc.failures, mc, 1)
bad("write_csv", "expected (path [, names [, options]])", "got 4 arguments", mc.write_csv, mc,
    "y.csv", nil, {}, 1)
bad("write_samples", "expected (path)", "got 2 arguments", mc.write_samples, mc, "z.csv", 1)
bad("uq.plot.tunnel", "expected { options }", "got 2 arguments", uq.plot.tunnel, {}, {})
bad("uq.plot.moments", "expected { options }", "got 2 arguments", uq.plot.moments, {}, {})
bad("uq.plot.histogram", "expected { options }", "got 2 arguments", uq.plot.histogram, {}, 1)
bad("uq.plot.sobol", "expected { options }", "got 2 arguments", uq.plot.sobol, {}, 1)

if #failures > 0 then
  error(#failures .. " of " .. count .. " cases failed:\n  " .. table.concat(failures, "\n  "))
end
assert(count >= 150, "the corpus has " .. count .. " cases; it should have at least 150")

-- what existed before the corpus still works
assert(run.status == "completed" and mc.done == 6 and math.abs(p:mean("y") - 1 / 3) < 1e-12)
print(string.format("bad_input_corpus: %d cases, all checks passed", count))
