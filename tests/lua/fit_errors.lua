-- fit_errors.lua - the error a fit reports against the error on new points,
-- and the fit check against the moments of the samples. The borehole
-- function (closed form; 8 inputs with their usual distributions, Harper
-- and Gupta 1983) from 100 and 200 LHS samples by lars, omp and ols, over
-- seeds: the reported error is within a factor 3 of the error on 10^4 new
-- points in most fits and never below a tenth of it (the corrected
-- leave-one-out error of OMP's own selection was 1e-4 to 1e-7 of it);
-- bench/error_ratio.lua gives the shares over 100 seeds.
local sanitized = os.getenv("MAVUQ_SANITIZED") == "1"

local borehole, inputs = require("borehole").f, require("borehole").inputs

-- The mean squared error of p's output y at the done samples of v over their variance.
local function validation_error(p, v)
  local points, y = v:points(), v:sample("y")
  local mean, sum, var = 0, 0, 0
  for i = 1, #y do mean = mean + y[i] / #y end
  for i = 1, #y do
    local e = p:eval(points[i]).y - y[i]
    sum, var = sum + e * e, var + (y[i] - mean)^2
  end
  return sum / var
end

local validation = uq.montecarlo(borehole, inputs, { samples = sanitized and 2000 or 10000,
                                                     seed = 99 })
local seeds = sanitized and 1 or 3
local fits, within = 0, 0
for _, n in ipairs { 100, 200 } do
  for _, method in ipairs { "lars", "omp", "ols" } do
    for seed = 1, seeds do
      local p = uq.pce(borehole, inputs, { method = method, samples = n, design = "lhs",
                                           seed = seed })
      local reported, actual = p:loo("y"), validation_error(p, validation)
      assert(reported >= actual / 10, string.format("%s, N = %d, seed %d: reported %.3g, "
        .. "error on new points %.3g", method, n, seed, reported, actual))
      fits = fits + 1
      if reported <= 3 * actual and reported >= actual / 3 then within = within + 1 end
    end
  end
end
assert(within >= 2 / 3 * fits, string.format("%d of %d fits within a factor 3", within, fits))
print(string.format("borehole: %d of %d reported errors within a factor 3 of the error on new "
                    .. "points, none below a tenth of it", within, fits))

-- The fit check, two-sided: order 1 on a strongly quadratic response of
-- uniform inputs (y = a + 2.1 a^2 + 0.3 b: the linear part holds 0.48 of
-- the variance, its std is 30% below the samples') from 300 samples is
-- warned about on every seed; correct fits on 12 to 15 samples never are.
local uniforms = { uq.uniform(-1, 1, "a"), uq.uniform(-1, 1, "b") }
local function quadratic(a, b) return a + 2.1 * a * a + 0.3 * b end
local variance = 1 / 3 + 2.1^2 * 4 / 45 + 0.09 / 3
local repeats, flagged, false_alarms, correct = sanitized and 3 or 10, 0, 0, 0
for seed = 1, repeats do
  local p = uq.pce(quadratic, uniforms, { order = 1, samples = 300, design = "lhs", seed = seed })
  assert(p:std("y") < 0.75 * math.sqrt(variance), "order 1 misses the quadratic part")
  if p.warning and p.warning:find("variance of 1 of 1 outputs falls short of their samples'",
                                  1, true) then
    flagged = flagged + 1
  end
  for _, options in ipairs { { order = 2, samples = 12 }, { method = "lars", samples = 15 },
                             { method = "omp", samples = 15 },
                             { method = "ols", samples = 15, max_order = 2 } } do
    options.seed, options.design = seed, "lhs"
    local q = uq.pce(quadratic, uniforms, options)
    correct = correct + 1
    if q.warning then false_alarms = false_alarms + 1 end
  end
end
assert(flagged == repeats, string.format("%d of %d too-small variances warned about", flagged,
                                         repeats))
assert(false_alarms == 0, string.format("%d of %d correct fits warned about", false_alarms,
                                        correct))
print(string.format("fit check: %d of %d too-small variances warned about, %d of %d correct "
                    .. "fits", flagged, repeats, false_alarms, correct))

-- The warning rule, in a child mavuq whose stderr is read: the fit prints
-- nothing; y at t = 1 (the quadratic, order 1: flagged) warns once, at its
-- first query, and y at t = 2 (linear, which order 1 fits exactly) never;
-- a refit (order 1 again) is a result of its own and warns once again, one whose
-- r.warning the script read does not, and a loaded result warns as the
-- saved one did (quantiles and probabilities unrefined: a refinement says
-- how it ended on a line of its own).
local check = require "check"
local dir = check.tempdir()
local child = assert(io.open(dir .. "/rule.lua", "w"))
child:write(string.format([[
local uniforms = { uq.uniform(-1, 1, "a"), uq.uniform(-1, 1, "b") }
local p = uq.pce(function(a, b) return { a + 2.1 * a * a + 0.3 * b, a + 0.3 * b } end, uniforms,
                 { order = 1, samples = 300, design = "lhs", seed = 1 })
local function queries(r, t)
  r:mean("y", t); r:std("y", t); r:var("y", t); r:sobol("y", t)
  r:quantile("y", 0.5, t, { refine = 0 }); r:probability("y", ">", 0, t, { refine = 0 })
  r:pdf("y", t)
end
io.stderr:write("fitted\n")
queries(p, 2)
io.stderr:write("unflagged queried\n")
queries(p, 1)
queries(p, 1)
io.stderr:write("flagged queried\n")
p:refit { order = 1 }:quantile("y", 0.5, 1, { refine = 0 })
io.stderr:write("refit queried\n")
local told = p:refit { order = 1 }
assert(told.warning)
queries(told, 1)
io.stderr:write("told queried\n")
p:save(%q)
local back = uq.load(%q)
queries(back, 2)
back:sobol("y", 1)
io.stderr:write("loaded queried\n")
]], dir .. "/rule.h5", dir .. "/rule.h5"))
child:close()
local run = assert(io.popen(string.format("%q %q 2>%q", arg[-1], dir .. "/rule.lua",
                                          dir .. "/rule.err")))
run:read("a")
assert(run:close(), "the child ran")
local err = check.read(dir .. "/rule.err")
local falls_short = "warning: the variance of y at t = 1 falls short of its samples' by more "
  .. "than 4 standard errors ("
local want = { { "fitted", nil }, { "unflagged queried", nil },
               { "flagged queried", "mean: " .. falls_short },
               { "refit queried", "quantile: " .. falls_short }, { "told queried", nil },
               { "loaded queried", "sobol: " .. falls_short } }
local at = 1
for _, step in ipairs(want) do
  local stop = assert(err:find(step[1] .. "\n", at, true), step[1] .. " in " .. err)
  local between = err:sub(at, stop - 1)
  if step[2] then
    assert(between:sub(1, #step[2]) == step[2] and select(2, between:gsub("\n", "")) == 1,
           "before '" .. step[1] .. "' one line: " .. step[2] .. "..., got: " .. between)
    assert(between:find("raise the degree or add samples", 1, true), between)
  else
    assert(between == "", "before '" .. step[1] .. "' nothing, got: " .. between)
  end
  at = stop + #step[1] + 1
end
assert(at == #err + 1, "nothing after the last step: " .. err:sub(at))
os.execute("rm -rf " .. dir)
print("warning rule: the fit silent, the flagged output warned once per result, the other never")
