-- calibrate.lua - uq.calibrate: bounded nonlinear least squares. On a
-- model linear in its parameters the fit and its covariance are those of
-- ordinary least squares in closed form; an exponential decay's decay rate,
-- fitted to 40 noisy data sets, falls within 2 reported standard errors of
-- the truth about 95% of the time; a synthetic closed loop (the quadrotor
-- under a PD, a mass and a rotor time constant to find) is recovered from
-- noisy records within 3 standard errors, its Jacobians run as ensembles;
-- Nelder-Mead finds the minimum of a residual that is not smooth; Ctrl-C
-- returns the fit so far; bad input is refused naming the field.
local check = require "check"
local refused = check.refused
uq.quiet(true)

local noise = check.normal_noise

-- y = a + b t: the closed-form OLS fit and covariance s^2 (X'X)^-1
local t, y, draw = {}, {}, noise(7)
for i = 1, 20 do
  t[i] = i / 10
  y[i] = 1.5 + 0.7 * t[i] + 0.05 * draw()
end
local function line(p)
  local out = {}
  for i = 1, #t do out[i] = p.a + p.b * t[i] end
  return out
end
local fit = uq.calibrate { model = line, parameters = { a = { -5, 5 }, b = { -5, 5 } },
                           targets = y }
local n, st, stt, sy, sty = #t, 0, 0, 0, 0
for i = 1, n do
  st, stt, sy, sty = st + t[i], stt + t[i] ^ 2, sy + y[i], sty + t[i] * y[i]
end
local det = n * stt - st * st
local b = (n * sty - st * sy) / det
local a = (sy - b * st) / n
local rss = 0
for i = 1, n do rss = rss + (y[i] - a - b * t[i]) ^ 2 end
local s2 = rss / (n - 2)
assert(fit.status == "converged" and fit.names[1] == "a" and fit.names[2] == "b", fit.report)
check.near(fit.parameters.a, a, 1e-8, "a")
check.near(fit.parameters.b, b, 1e-8, "b")
check.near(fit.covariance[1][1], s2 * stt / det, 1e-6 * s2 * stt / det, "var(a)")
check.near(fit.covariance[2][2], s2 * n / det, 1e-6 * s2 * n / det, "var(b)")
check.near(fit.covariance[1][2], -s2 * st / det, 1e-6 * s2 * st / det, "cov(a, b)")
check.near(fit.cost, rss / 2, 1e-10, "cost")
check.near(fit.std_errors.b, math.sqrt(s2 * n / det), 1e-6 * math.sqrt(s2 * n / det), "SE(b)")

-- y = A exp(-k t) + noise (sigma 0.02), 40 data sets: |k - 1.3| < 2 SE
-- about 95% of the time (the linearised covariance of a nonlinear fit)
local covered, reps = 0, 40
for r = 1, reps do
  local obs, e = {}, noise(100 + r)
  for i = 1, 25 do obs[i] = 2 * math.exp(-1.3 * (i / 10)) + 0.02 * e() end
  local f = uq.calibrate {
    model = function(p)
      local out = {}
      for i = 1, 25 do out[i] = p.A * math.exp(-p.k * (i / 10)) end
      return out
    end,
    parameters = { A = { 0.5, 5 }, k = uq.uniform(0.1, 5) }, targets = obs }
  assert(f.status == "converged", f.report)
  if math.abs(f.parameters.k - 1.3) < 2 * f.std_errors.k then covered = covered + 1 end
end
assert(covered >= 34, string.format("2-SE intervals covered k %d of %d times", covered, reps))
print(string.format("exponential decay: 2-SE intervals cover k %d of %d times", covered, reps))

-- a synthetic closed loop: a PD designed for 0.45 kg (written in Lua, so
-- that the design does not follow the sampled mass, as the built-in
-- controllers' follows the nominal one) flies a climb; the records of r_z
-- and of rotor 1's speed (noise 2 mm and 0.5 rad/s) made with mass 0.47 kg
-- and tau_rotor 6.1 ms give both back within 3 standard errors
local pd = uq.controller.define {
  name = "pd45", params = { { name = "design_mass", default = 0.45, unit = "kg" } },
  update = function(t, state, reference, p, vehicle)
    local f = {}
    for k = 1, 3 do
      local e = reference.v[k] + 2 * (reference.r[k] - state.r[k]) - state.v[k]
      f[k] = p.design_mass * 5 * e
    end
    return f[1], f[2], f[3] + p.design_mass * vehicle.g
  end }
local function loop(mass, tau)
  return uq.scenario { plant = uq.plant.quadrotor { mass = mass, tau_rotor = tau },
                       controller = pd {}, speed = 1, duration = 2,
                       waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, output_rate = 50 }
end
local truth = loop(0.47, 0.0061):run()
local e = noise(3)
local rz = { t = {}, value = {} }
local om = { t = {}, value = {} }
for i, ti in ipairs(truth:times()) do
  rz.t[i], rz.value[i] = ti, truth:series("rz")[i] + 0.002 * e()
  om.t[i], om.value[i] = ti, truth:series("omega1")[i] + 0.5 * e()
end
local s = loop(uq.uniform(0.35, 0.6, "mass"), uq.uniform(0.002, 0.02, "tau"))
local cl = uq.calibrate { model = s, targets = { rz = rz, omega1 = om },
                          weights = { rz = 1 / 0.002, omega1 = 1 / 0.5 } }
assert(cl.status == "converged", cl.report)
for name, want in pairs { mass = 0.47, tau = 0.0061 } do
  local got, se = cl.parameters[name], cl.std_errors[name]
  assert(se > 0 and math.abs(got - want) < 3 * se,
         string.format("%s: %.6g +- %.2g, truth %g", name, got, se, want))
end
print("closed loop: " .. cl.report)

-- Nelder-Mead where the residual has a kink at its minimum
local nm = uq.calibrate { model = function(p) return math.abs(p.x - 0.3) + (p.y + 0.2) ^ 2 end,
                          parameters = { x = { -1, 1 }, y = { -1, 1 } }, targets = 0,
                          method = "nelder_mead" }
assert(math.abs(nm.parameters.x - 0.3) < 1e-4 and math.abs(nm.parameters.y + 0.2) < 1e-2,
       nm.report)

-- Ctrl-C (SIGINT from a background shell, in a child mavuq) stops a
-- calibration at its next model run: the fit so far comes back, status
-- "interrupted", and the code stops at the next line (the model's first
-- call is its nominal run: the sixth call is the fifth evaluation)
local dir = check.tempdir()
local script = assert(io.open(dir .. "/stop.lua", "w"))
script:write([[
local calls = 0
local ok, e = pcall(function()
  fit = uq.calibrate { model = function(p) calls = calls + 1; if calls == 6 then os.execute("(sleep 0.1; kill -INT $PPID) &") while true do end end return (p.x - 0.3) ^ 2 end, parameters = { x = { 0, 1 } }, targets = 0 }
  calls = -1
end)
print(ok, tostring(e):match("interrupted!$"), calls ~= -1, fit.status, fit.evaluations)
]])
script:close()
local p = assert(io.popen(string.format("%q %q 2>%q", arg[-1], dir .. "/stop.lua",
                                        dir .. "/stop.err")))
local out = p:read("a")
p:close()
assert(out == "false\tinterrupted!\ttrue\tinterrupted\t4\n", "interrupted: " .. out)
assert(check.read(dir .. "/stop.err"):find("uq.calibrate: interrupted after 4 evaluations; the fit "
                                           .. "so far is returned", 1, true),
       check.read(dir .. "/stop.err"))
os.execute("rm -rf " .. dir)

-- refused, naming the field
local base = { model = line, parameters = { a = { -5, 5 }, b = { -5, 5 } }, targets = y }
local function with(changes)
  local o = {}
  for k, v in pairs(base) do o[k] = v end
  for k, v in pairs(changes) do o[k] = v end
  return o
end
local fn = "uq.calibrate: "
refused({ fn .. "option 'method': expected one of 'lm', 'nelder_mead', got 'newton'" },
        uq.calibrate, with { method = "newton" })
refused({ fn .. "parameters.a: expected { lo, hi }" }, uq.calibrate,
        with { parameters = { a = { 5, -5 }, b = { -5, 5 } } })
refused({ fn .. "parameters.a: expected { lo, hi } or a random input, got string" },
        uq.calibrate, with { parameters = { a = "x", b = { -5, 5 } } })
refused({ fn .. "model: expected 20 numbers (one per target), got 3 values" }, uq.calibrate,
        with { model = function() return { 1, 2, 3 } end })
refused({ fn .. "model: f failed at the nominal point: ", "boom" }, uq.calibrate,
        with { model = function() error("boom") end })
refused({ fn .. "start.a: expected a number in [" }, uq.calibrate, with { start = { a = 9 } })
refused({ fn .. "option 'targets': expected a number or a table, got string" }, uq.calibrate,
        with { targets = "y" })
refused({ fn .. "targets: expected a number or an array of 1 to" }, uq.calibrate,
        with { targets = {} })
refused({ fn .. "option 'model': expected a function or a scenario, got number" }, uq.calibrate,
        with { model = 3 })
refused({ fn .. "targets: no output 'rzz'", "rz" }, uq.calibrate,
        { model = s, targets = { rzz = 1 } })
refused({ fn .. "targets.rz: expected { t = {...}, value = {...} } for a series" },
        uq.calibrate, { model = s, targets = { rz = 1 } })
refused({ fn .. "targets.rz.t[1]: t: expected a time in [0, 2]" }, uq.calibrate,
        { model = s, targets = { rz = { t = { 9 }, value = { 1 } } } })
refused({ fn .. "parameters.mass: expected bounds within the input's" }, uq.calibrate,
        { model = s, parameters = { mass = { 0.1, 0.5 } }, targets = { rmse_z = 0 } })
refused({ fn .. "no option 'colour' (options: model, parameters, start, targets, weights, " ..
          "method, max_evaluations, tolerance, threads, seed, design)" }, uq.calibrate,
        with { colour = 1 })
refused({ fn .. "no option 'tolerence' (did you mean 'tolerance'?)" }, uq.calibrate,
        with { tolerence = 1e-6 })
refused({ fn .. "option 'method': expected one of 'lm', 'nelder_mead', got 'nelder-mead' " ..
          "(did you mean 'nelder_mead'?)" }, uq.calibrate, with { method = "nelder-mead" })
refused({ fn .. "option 'tolerance': expected a number in (0, 1), got 2" }, uq.calibrate,
        with { tolerance = 2 })
refused({ fn .. "option 'max_evaluations': expected an integer in [0, 2147483647], got 1.5" },
        uq.calibrate, with { max_evaluations = 1.5 })
print("calibrate: ok")
