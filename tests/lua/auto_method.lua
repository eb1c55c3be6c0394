-- auto_method.lua - the default method against known answers, with no
-- option but the run count: the Ishigami function (3 uniform inputs,
-- a = 7, b = 0.1) from 200 LHS runs has every first and total Sobol index
-- within 0.005 of its closed form (Sobol' 1993, Homma and Saltelli 1996);
-- the borehole function (8 inputs, normal, lognormal and uniform; Harper
-- and Gupta 1983) from 200 runs has an error on 10^4 new points below 1e-4
-- of its variance, and the error auto reports lies within a factor 3 of
-- it. Over seeds; one seed and 2000 new points under the sanitizers.
local sanitized = os.getenv("MAVUQ_SANITIZED") == "1"
local seeds = sanitized and 1 or 3
local pi = math.pi

local box = { uq.uniform(-pi, pi, "x1"), uq.uniform(-pi, pi, "x2"), uq.uniform(-pi, pi, "x3") }
local function ishigami(x1, x2, x3) return math.sin(x1) + 7 * math.sin(x2)^2 + 0.1 * x3^4 * math.sin(x1) end
local a, b = 7, 0.1
local V1, V2 = 0.5 * (1 + b * pi^4 / 5)^2, a^2 / 8
local V13 = b^2 * pi^8 * (1 / 18 - 1 / 50)
local V = V1 + V2 + V13
local first = { x1 = V1 / V, x2 = V2 / V, x3 = 0 }
local total = { x1 = (V1 + V13) / V, x2 = V2 / V, x3 = V13 / V }
for seed = 1, seeds do
  local p = uq.pce(ishigami, box, { samples = 200, seed = seed })
  assert(p.method == "auto", tostring(p))
  local s = p:sobol("y")
  for name in pairs(first) do
    assert(math.abs(s.first[name] - first[name]) <= 0.005 and
           math.abs(s.total[name] - total[name]) <= 0.005,
           string.format("Ishigami, seed %d: %s first %.4f (%.4f), total %.4f (%.4f)", seed, name,
                         s.first[name], first[name], s.total[name], total[name]))
  end
end

local borehole, inputs = require("borehole").f, require("borehole").inputs
local new = uq.montecarlo(borehole, inputs, { samples = sanitized and 2000 or 10000, seed = 99 })
local points, y = new:points(), new:sample("y")
for seed = 1, seeds do
  local p = uq.pce(borehole, inputs, { samples = 200, seed = seed })
  local predicted, mean, sum, var = p:eval(points), 0, 0, 0
  for i = 1, #y do mean = mean + y[i] / #y end
  for i = 1, #y do
    sum, var = sum + (predicted[i].y - y[i])^2, var + (y[i] - mean)^2
  end
  local actual, reported = sum / var, p:loo("y")
  assert(actual <= 1e-4, string.format("borehole, seed %d: error %.3g on new points", seed, actual))
  assert(reported <= 3 * actual and reported >= actual / 3,
         string.format("borehole, seed %d: reported %.3g, error on new points %.3g", seed,
                       reported, actual))
end
print(string.format("auto: Ishigami within 0.005, borehole below 1e-4 with its error within a "
                    .. "factor 3, %d seeds", seeds))
