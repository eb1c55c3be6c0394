-- sparse.lua - sparse and adaptive PCE against facts that do not come from
-- the fits: the analytic Sobol indices of the Ishigami function (LARS and
-- OMP from 200 LHS samples), the corrected leave-one-out error against the
-- error on independent points (10 000 of Ishigami, 4000 of a closed-loop
-- output), compressed trajectories with every mode kept against fits time
-- by time and against the dense regression, enrichment against the design
-- asked for at once (and the runs it makes, counted), and refused options.
local check = require "check"
local pi = math.pi

-- Ishigami, a = 7, b = 0.1, on U(-pi, pi)^3: variances of Sobol (1993)
local a, b = 7, 0.1
local function ishigami(x1, x2, x3) return math.sin(x1) + a * math.sin(x2)^2 + b * x3^4 * math.sin(x1) end
local inputs = { uq.uniform(-pi, pi, "x1"), uq.uniform(-pi, pi, "x2"), uq.uniform(-pi, pi, "x3") }
local V1 = 0.5 * (1 + b * pi^4 / 5)^2
local V2 = a^2 / 8
local V13 = b^2 * pi^8 * (1 / 18 - 1 / 50)
local V = V1 + V2 + V13
local first = { x1 = V1 / V, x2 = V2 / V, x3 = 0 }
local total = { x1 = (V1 + V13) / V, x2 = V2 / V, x3 = V13 / V }

-- The mean squared error of output name of p on the done samples of v,
-- relative to their variance.
local function validation_error(p, v, name)
  local points, y = v:points(), v:sample(name)
  local sum, mean = 0, 0
  for i = 1, #y do mean = mean + y[i] / #y end
  local var = 0
  for i = 1, #y do
    local e = p:eval(points[i])[name] - y[i]
    sum, var = sum + e * e, var + (y[i] - mean)^2
  end
  return sum / var
end

local validation = uq.montecarlo(ishigami, inputs, { samples = 10000, seed = 99 })
for _, method in ipairs { "lars", "omp" } do
  local p = uq.pce(ishigami, inputs, { method = method, samples = 200, design = "lhs", seed = 3,
                                       max_order = 12 })
  assert(p.method == method and p.kind == "pce", tostring(p))
  local s = p:sobol("y")
  for name, want in pairs(first) do
    check.near(s.first[name], want, 0.02, method .. " first index of " .. name)
    check.near(s.total[name], total[name], 0.02, method .. " total index of " .. name)
  end
  check.near(p:mean("y"), a / 2, 0.02 * math.sqrt(V), method .. " mean")
  -- honest errors: a degree low enough that the error is well above rounding
  local q = uq.pce(ishigami, inputs, { method = method, samples = 200, design = "lhs", seed = 3,
                                       max_order = 7 })
  local loo, err = q:loo("y"), validation_error(q, validation, "y")
  assert(loo > 1e-6, method .. ": the error should be far above rounding, got " .. loo)
  assert(math.abs(loo / err - 1) <= 0.3, string.format("%s: corrected LOO %.4g against the "
                                                       .. "validation error %.4g", method, loo, err))
end

-- normal inputs and a bounded, oscillating response: E cos(2a) = e^-2,
-- Var cos(2a) = (1 + e^-8) / 2 - e^-4, Var sin(3b) = (1 - e^-18) / 2. The
-- Hermite chaos of high degree swings in the tails, where no sample is,
-- and says so; mapped to uniform germs it holds.
local e = math.exp
local va, vb = (1 + e(-8)) / 2 - e(-4), 0.25 * (1 - e(-18)) / 2
local function wavy(x, y) return math.cos(2 * x) + 0.5 * math.sin(3 * y) end
local normals = { uq.normal(0, 1, "a"), uq.normal(0, 1, "b") }
for _, method in ipairs { "lars", "omp" } do
  local u = uq.pce(wavy, normals, { method = method, samples = 200, max_order = 14,
                                    transform = "uniform" })
  check.near(u:mean("y"), e(-2), 0.005, method .. " uniform: mean")
  check.near(u:var("y"), va + vb, 0.02 * (va + vb), method .. " uniform: variance")
  check.near(u:sobol("y").first.a, va / (va + vb), 0.01, method .. " uniform: first index of a")
  assert(u.warning == nil, tostring(u.warning))
  local h = uq.pce(wavy, normals, { method = method, samples = 200, max_order = 14 })
  assert(h:var("y") > 1.5 * (va + vb), method .. ": the Hermite chaos should overshoot here")
  assert(h.warning and h.warning:find("exceeds their samples'", 1, true), tostring(h.warning))
  assert(u:terms("y")[2] and #u:terms("y")[2] == 2, "terms in two inputs")
end

-- a beta input through its own CDF: y = 10 b + 0.5 n, b beta(2, 5) on [0, 0.2]:
-- Var b = 0.04 alpha beta / ((alpha + beta)^2 (alpha + beta + 1)), S_b = 100 Var b / Var y
-- (test_transform checks every distribution; this is the shell's view of it)
local var_b = 100 * 0.04 * 10 / (49 * 8)
for _, method in ipairs { "lars", "omp", "ols" } do
  local r = uq.pce(function(b, n) return 10 * b + 0.5 * n end,
                   { uq.beta(2, 5, 0, 0.2, "b"), uq.normal(0, 1, "n") },
                   { method = method, samples = 200, transform = "uniform" })
  check.near(r:var("y"), var_b + 0.25, 0.02 * (var_b + 0.25), method .. " beta: variance")
  check.near(r:sobol("y").first.b, var_b / (var_b + 0.25), 0.01, method .. " beta: S_b")
end

-- a closed-loop output: the RMSE of r_x under a gust of random amplitude and frequency
local Q = uq.plant.quadrotor
local s = uq.scenario { plant = Q {}, controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05, "ax"), 0, 0 },
                                           frequency = { uq.uniform(2, 4, "fx"), 1, 1 } },
  waypoints = { { 0, 0, 0 }, { 1, 0, 0.5 } }, speed = 1, duration = 2 }
-- 4000 of these runs validate, 2000 under the sanitizers (MAVUQ_SANITIZED).
-- On 10 000 LOO / error is 1.105, on their first 4000 1.090, on their
-- first 2000 1.108; over blocks of n of the 10 000 the ratio spreads as
-- 1 / sqrt(n), by 0.054 (standard deviation) on blocks of 2000: the
-- tolerance of 0.3 is 5 of its deviations away on 4000, 3.6 on 2000.
local closed = s:montecarlo { samples = os.getenv("MAVUQ_SANITIZED") and 2000 or 4000, seed = 9,
                              outputs = { "rx" } }
local p = s:surrogate { method = "lars", samples = 200, design = "lhs", seed = 3, outputs = { "rx" },
                        max_order = 6 }
local loo, err = p:loo("rmse_x"), validation_error(p, closed, "rmse_x")
assert(loo > 1e-8, "closed loop: the error should be far above rounding, got " .. loo)
assert(math.abs(loo / err - 1) <= 0.3, string.format("closed loop: corrected LOO %.4g against "
                                                     .. "the validation error %.4g", loo, err))
assert(tostring(p):find("rx: %d+ modes, %d+ terms, degree %d, error <= "), tostring(p))
assert(tostring(p):find("rmse_x: %d+ terms, degree %d, error "), tostring(p))

-- compression is exact: every mode kept and one degree, least squares on
-- the modes equals least squares time by time, and the dense regression
local function wave(x1, x2, x3)
  local y = {}
  for k = 1, 40 do
    local t = 0.1 * k
    y[k] = math.sin(t * (1 + 0.3 * x1)) * math.exp(0.2 * x2) + t * x3 * x1
  end
  return y
end
local wave_inputs = { uq.normal(0, 1, "x1"), uq.uniform(-1, 1, "x2"), uq.normal(0.5, 0.2, "x3") }
local base = uq.montecarlo(wave, wave_inputs, { samples = 80, design = "lhs", seed = 5 })
local modes = base:refit { method = "ols", min_order = 3, max_order = 3, compression = 0 }
local times = base:refit { method = "ols", min_order = 3, max_order = 3, series = "times" }
local dense = base:refit { method = "pce_regression", order = 3 }
assert(tostring(modes):find("y: 40 modes"), tostring(modes))
local probe = { { 0.3, -0.2, 0.9 }, { -1.1, 0.7, 0.1 } }
for _, other in ipairs { times, dense } do
  local m1, v1, l1 = modes:mean("y"), modes:var("y"), modes:loo("y")
  local m2, v2, l2 = other:mean("y"), other:var("y"), other:loo("y")
  for k = 1, 40 do
    check.near(m1[k], m2[k], 1e-10 * (1 + math.abs(m2[k])), "compressed mean at " .. k)
    check.near(v1[k], v2[k], 1e-10 * (1 + v2[k]), "compressed variance at " .. k)
    if other == times then -- the dense regression's LOO is not corrected
      check.near(l1[k], l2[k], 1e-10 * l2[k], "compressed LOO at " .. k)
    end
    local s1, s2 = modes:sobol("y", 0.1 * k), other:sobol("y", 0.1 * k)
    for _, name in ipairs { "x1", "x2", "x3" } do
      check.near(s1.total[name], s2.total[name], 1e-9, "compressed total index at " .. k)
    end
  end
  for _, xi in ipairs(probe) do
    local e1, e2 = modes:eval(xi).y, other:eval(xi).y
    for k = 1, 40 do check.near(e1[k], e2[k], 1e-10 * (1 + math.abs(e2[k])), "compressed eval") end
  end
end
-- with compression the modes are fewer, and the fit still close
local few = base:refit { method = "ols", min_order = 3, max_order = 3, compression = 1e-6 }
local kept = tonumber(tostring(few):match("y: (%d+) modes"))
assert(kept < 40, tostring(few))

-- enrichment: 150 then 150 more of the Sobol' sequence is the design of 300
local calls = 0
local function counted(x1, x2, x3) calls = calls + 1 return x1 + 1000 * x2 + 1e6 * x3 end
for _, design in ipairs { "sobol", "halton", "mc" } do
  calls = 0
  local r = uq.montecarlo(counted, wave_inputs, { samples = 150, design = design, seed = 4 })
  local r2 = r:enrich { samples = 150 }
  -- each ensemble runs f once more, at the nominal point, for the outputs' shape
  assert(calls == 302, design .. ": " .. calls .. " runs for 150 + 150 and 2 nominal")
  assert(r.samples == 150 and r2.samples == 300, design .. ": the first result is kept")
  local once = uq.montecarlo(counted, wave_inputs, { samples = 300, design = design, seed = 4 })
  local y2, y = r2:sample("y"), once:sample("y")
  assert(#y2 == 300, design)
  for i = 1, 300 do assert(y2[i] == y[i], design .. ": sample " .. i .. " differs") end
end
-- a scenario's ensemble enriched: only the new runs, the same runs as at once
local part = s:surrogate { method = "lars", samples = 20, design = "sobol", outputs = { "rx" },
                           max_order = 2 }
local joined, whole = part:enrich { samples = 20 },
  s:surrogate { method = "lars", samples = 40, design = "sobol", outputs = { "rx" }, max_order = 2 }
assert(joined.samples == 40 and joined.method == "lars", tostring(joined))
assert(joined:std("rx", 1.5) == whole:std("rx", 1.5), "an enriched scenario differs")
-- an enriched surrogate is refitted with its own method and options
calls = 0
local sp = uq.pce(counted, wave_inputs, { method = "omp", samples = 40, design = "sobol",
                                           max_order = 2 })
local sp2 = sp:enrich { samples = 24 }
assert(calls == 66 and sp2.method == "omp" and sp2.samples == 64, tostring(sp2))
check.near(sp2:mean("y"), 0 + 0 + 1e6 * 0.5, 1e-6, "the mean of a linear function")
-- an unscrambled Sobol' sequence continues unscrambled
local plain = uq.montecarlo(counted, wave_inputs, { samples = 8, design = "sobol", scramble = false })
local plain2 = plain:enrich { samples = 8 }
local once = uq.montecarlo(counted, wave_inputs, { samples = 16, design = "sobol", scramble = false })
for i, y in ipairs(once:sample("y")) do assert(plain2:sample("y")[i] == y, "plain " .. i) end

-- refusals name the field
check.refused({ "min_order", "max_order = 2", "got 3" }, uq.pce, ishigami, inputs,
              { method = "lars", samples = 50, min_order = 3, max_order = 2 })
check.refused({ "q", "(0, 1]" }, uq.pce, ishigami, inputs, { method = "omp", samples = 50, q = 0 })
check.refused({ "series", "modes", "times" }, uq.pce, ishigami, inputs,
              { method = "omp", samples = 50, series = "both" })
check.refused({ "samples", "expected at least" }, uq.pce, ishigami, inputs,
              { method = "ols", samples = 30, min_order = 5 })
check.refused({ "scramble", "sobol" }, uq.montecarlo, ishigami, inputs,
              { samples = 8, design = "lhs", scramble = false })
check.refused({ "scramble", "boolean" }, uq.montecarlo, ishigami, inputs,
              { samples = 8, design = "sobol", scramble = 1 })
check.refused({ "samples" }, validation.enrich, validation, {})
print("sparse: all checks passed")
