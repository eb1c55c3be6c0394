-- calibrate_status.lua - uq.calibrate says why a fit is not to be trusted:
-- a cost that overflows is an error, never convergence; a fit on a bound
-- lies on it exactly and has status "at_bound"; messages name the
-- parameters; a scenario's controller is designed on each candidate's
-- vehicle, so that mass and k_f come back from a log made by the closed
-- loop at known values (a controller designed on the scenario's nominal
-- vehicle misses them, with a caution); a caution names a pair that is
-- not identifiable apart and an s^2 far above 1, printed once.
--
-- Under the sanitizers (MAVUQ_SANITIZED) the repeated fits are 8 rather
-- than 20, at least 6 of them within 2 standard errors (17 of 20 here).
local check = require "check"
local refused = check.refused
uq.quiet(true)
local sanitized = os.getenv("MAVUQ_SANITIZED") ~= nil
local fn = "uq.calibrate: "

local noise = check.normal_noise

-- a cost that overflows: residuals of 1e200 are finite, their squares are
-- not; the start's cost names the point and the residual
refused({ fn .. "the cost at the start (a = 1.5): expected a finite number, got inf",
          "residuals as large as 5e+199 (residual 1)" }, uq.calibrate,
        { model = function(p) return 1e200 * p.a end, parameters = { a = { 0, 3 } },
          targets = 1e200 })
-- weights that scale the same residuals down fit it: a = 1
local scaled = uq.calibrate { model = function(p) return 1e200 * p.a end,
                              parameters = { a = { 0, 3 } }, targets = 1e200, weights = 1e-200 }
assert(scaled.status == "converged" and math.abs(scaled.parameters.a - 1) < 1e-8, scaled.report)
-- derivatives that overflow at a zero residual (1e170 per unit of a)
refused({ fn .. "the derivatives of the residuals by a at a = 0.5: expected finite numbers" },
        uq.calibrate, { model = function(p) return 1e170 * (p.a - 0.5) end,
                        parameters = { a = { 0, 1 } }, targets = 0 })
-- a value that is not a number names the point, by the parameters' names
refused({ fn .. "model: f returned nan at index 1 of sample 1 (speed = ",
          "expected finite numbers" }, uq.calibrate,
        { model = function(p) return p.speed > 2.5 and 0 / 0 or p.speed end,
          parameters = { speed = { 0, 4 } }, targets = 3 })

-- on a bound: y = a against a target above the box ends on its upper end
-- exactly (the support of uq.uniform(6e-6, 1e-5) is [6e-6, 1e-5]), "at_bound";
-- the model is never called past it, not even by an ulp
local most = -math.huge
local up = uq.calibrate { model = function(p)
                            most = math.max(most, p.a)
                            return { p.a, 2 * p.a }
                          end,
                          parameters = { a = uq.uniform(6e-6, 1e-5) }, targets = { 2e-5, 4e-5 },
                          weights = 1e5 }
assert(up.status == "at_bound" and up.parameters.a == 1e-5 and up.at_bound.a == "upper",
       string.format("%s: a = %.17g", up.report, up.parameters.a))
assert(most == 1e-5, string.format("the model was called at a = %.17g", most))
assert(up.report:find("a = 1e-05 +- ", 1, true) and up.report:find("(on its upper bound)", 1, true),
       up.report)
local down = uq.calibrate { model = function(p) return p.a end, parameters = { a = { 2, 5 } },
                            targets = 1 }
assert(down.status == "at_bound" and down.parameters.a == 2 and down.at_bound.a == "lower",
       down.report)
assert(next(uq.calibrate { model = function(p) return p.a end, parameters = { a = { 2, 5 } },
                           targets = 3 }.at_bound) == nil, "a fit inside its box is on no bound")

-- the closed loop of the built-in PID, designed for the vehicle it flies
local function loop(mass, k_f, waypoints)
  return uq.scenario { plant = uq.plant.quadrotor { mass = mass, k_f = k_f },
                       controller = uq.controller.pid {}, speed = 1, duration = 3,
                       waypoints = waypoints, output_rate = 20 }
end
local climb_and_go = { { 0, 0, 0 }, { 0, 0, 1 }, { 1, 0, 1 } }

-- a run that fails names its point: at the heavy end of the mass's box,
-- where a rotor speed of 2000 rad/s draws the fit, the hover thrust (31.4
-- N) lies above the PID's limit, f_max cos(phi_max) = 24.5 N (f_max 0.8
-- of the rotors' most, 4 k_f w_max^2 = 35.3 N at the default k_f, w_max)
refused({ fn .. "the run at mass = 3.2 failed: pid: f_max_ratio: expected the hover thrust" },
        uq.calibrate, { model = loop(uq.uniform(0.3, 3.2, "mass"), nil,
                                     { { 0, 0, 0 }, { 0, 0, 1 } }),
                        targets = { omega1 = { t = { 1 }, value = { 2000 } } } })

-- a scenario's k_f beyond its box: the fit on the upper bound exactly (a
-- greater k_f turns the rotors slower), where it was once clamped an ulp
-- past it and refused
local fast = loop(0.45, 1.3e-5, climb_and_go):run()
local kf_only = loop(0.45, uq.uniform(6e-6, 1e-5, "k_f"), climb_and_go)
local edge = uq.calibrate { model = kf_only,
                            targets = { omega1 = { t = fast:times(),
                                                   value = fast:series("omega1") } } }
assert(edge.status == "at_bound" and edge.parameters.k_f == 1e-5 and edge.at_bound.k_f == "upper",
       string.format("%s: k_f = %.17g", edge.report, edge.parameters.k_f))

-- a synthetic log: the loop at mass 0.5 kg and k_f 8e-6, r_z and rotor 1's
-- speed recorded with Gaussian noise of 2 mm and 0.5 rad/s
local truth = { mass = 0.5, k_f = 8e-6 }
local sigma = { rz = 0.002, omega1 = 0.5 }
local function log_of(run, seed)
  local e, log = noise(seed), {}
  for name, sd in pairs(sigma) do
    log[name] = { t = run:times(), value = {} }
    for i, v in ipairs(run:series(name)) do log[name].value[i] = v + sd * e() end
  end
  return log
end
local flown = loop(truth.mass, truth.k_f, climb_and_go):run()
local unknown = loop(uq.uniform(0.35, 0.6, "mass"), uq.uniform(6e-6, 1e-5, "k_f"), climb_and_go)
local weights = { rz = 1 / sigma.rz, omega1 = 1 / sigma.omega1 }
local function fit_log(log, design)
  return uq.calibrate { model = unknown, targets = log, weights = weights, design = design }
end
local function within(fit, name, k)
  return math.abs(fit.parameters[name] - truth[name]) < k * fit.std_errors[name]
end

-- one log: both within 2 SE, s^2 near 1 (121 residuals less 2 parameters:
-- s^2 has a standard deviation of 0.13), no caution
local one = fit_log(log_of(flown, 11))
assert(one.status == "converged" and one.caution == nil and within(one, "mass", 2) and
       within(one, "k_f", 2), one.report)
assert(one.s2 > 0.6 and one.s2 < 1.4, string.format("s^2 = %g", one.s2))

-- 20 logs of other noise: the truth within 2 SE at least 17 times each
local repeats, need = sanitized and 8 or 20, sanitized and 6 or 17
local covered = { mass = 0, k_f = 0 }
for r = 1, repeats do
  local f = fit_log(log_of(flown, 100 + r))
  assert(f.status == "converged", f.report)
  for name in pairs(truth) do
    if within(f, name, 2) then covered[name] = covered[name] + 1 end
  end
end
print(string.format("the log's mass and k_f within 2 SE: %d and %d of %d fits", covered.mass,
                    covered.k_f, repeats))
assert(covered.mass >= need and covered.k_f >= need,
       string.format("mass %d, k_f %d of %d within 2 SE", covered.mass, covered.k_f, repeats))

-- the controller designed on the nominal vehicle (the box's centre) flies
-- another loop than the log's: the fit misses and says its residuals are
-- far above the noise
local nominal = fit_log(log_of(flown, 11), "nominal")
assert(nominal.caution and nominal.caution:find("s^2 = ", 1, true) and nominal.s2 > 4 and
       not within(nominal, "mass", 2), nominal.report)
print("designed on the nominal vehicle: " .. nominal.report)

-- a climb alone: r_z does not depend on mass or k_f under a controller
-- designed for them, the rotors' speed on m / k_f alone (hover at
-- sqrt(m g / (4 k_f))): the pair is not identifiable apart, its ratio is
local straight = { { 0, 0, 0 }, { 0, 0, 1 } }
local climb = loop(truth.mass, truth.k_f, straight):run()
local pair = uq.calibrate { model = loop(uq.uniform(0.35, 0.6, "mass"),
                                         uq.uniform(6e-6, 1e-5, "k_f"), straight),
                            targets = log_of(climb, 5), weights = weights }
assert(pair.caution and pair.caution:find("mass and k_f are not identifiable apart", 1, true),
       pair.report)
local ratio = pair.parameters.mass / pair.parameters.k_f
check.near(ratio, truth.mass / truth.k_f, 1e-3 * truth.mass / truth.k_f, "m / k_f")
print("a climb alone: " .. pair.report)

-- a function of a product: a and b not identifiable apart
local t, y = {}, {}
for i = 1, 10 do t[i], y[i] = i / 10, 1.2 * i / 10 end
local product = uq.calibrate { model = function(p)
                                 local out = {}
                                 for i = 1, #t do out[i] = p.a * p.b * t[i] end
                                 return out
                               end,
                               parameters = { a = { 0.5, 2 }, b = { 0.5, 2 } }, targets = y }
assert(product.caution and product.caution:find("a and b are not identifiable apart", 1, true),
       product.report)

-- s^2 far above 1: weights that assume a tenth of the noise there is
local e, line_y = noise(3), {}
for i = 1, 30 do line_y[i] = 1 + 2 * (i / 10) + 0.05 * e() end
local function line(p)
  local out = {}
  for i = 1, 30 do out[i] = p.a + p.b * (i / 10) end
  return out
end
local honest = uq.calibrate { model = line, parameters = { a = { -5, 5 }, b = { -5, 5 } },
                              targets = line_y, weights = 1 / 0.05 }
assert(honest.caution == nil and honest.s2 < 2, honest.report)
local tight = uq.calibrate { model = line, parameters = { a = { -5, 5 }, b = { -5, 5 } },
                             targets = line_y, weights = 1 / 0.005 }
assert(tight.caution and tight.caution:find("s^2 = ", 1, true) and tight.s2 > 50, tight.report)
check.near(tight.s2, 100 * honest.s2, 1e-6 * tight.s2, "s^2 scales as the weights squared")

-- the caution printed once, on stderr, by a child mavuq
local dir = check.tempdir()
local script = assert(io.open(dir .. "/caution.lua", "w"))
script:write([[
local fit = uq.calibrate { model = function(p) return { p.a * p.b, 2 * p.a * p.b, 3 * p.a * p.b } end,
                           parameters = { a = { 0.5, 2 }, b = { 0.5, 2 } }, targets = { 1, 2, 3 } }
print(fit.caution ~= nil)
]])
script:close()
local p = assert(io.popen(string.format("%q %q 2>%q", arg[-1], dir .. "/caution.lua",
                                        dir .. "/caution.err")))
local out = p:read("a")
p:close()
local err = check.read(dir .. "/caution.err")
local _, printed = err:gsub("uq%.calibrate: caution: ", "")
assert(out == "true\n" and printed == 1 and err:find("a and b are not identifiable apart", 1, true),
       out .. err)
os.execute("rm -rf " .. dir)

-- design is a scenario's: a function model takes none
refused({ fn .. "option 'design': expected none for a function model" }, uq.calibrate,
        { model = line, parameters = { a = { -5, 5 }, b = { -5, 5 } }, targets = line_y,
          design = "nominal" })
refused({ fn .. "option 'design': expected one of 'candidate', 'nominal', got 'centre'" },
        uq.calibrate, { model = unknown, targets = { rmse_z = 0 }, design = "centre" })
print("calibrate_status: ok")
