-- sensors.lua - sensors through scenarios: uq.sensor and the scenario's
-- sensor field, what a run records of it, bad parameters refused naming
-- the field, an ensemble of a noisy sensor the same on 1 and 2 threads,
-- saved and loaded whole, its checkpoint refused by an ensemble of another
-- sensor, a bias as a random input (a PCE of it fitted, the noise refused).
local check = require "check"

local function scenario(sensor)
  return uq.scenario {
    plant = uq.plant.quadrotor {}, controller = uq.controller.pid {}, sensor = sensor,
    waypoints = { { 0, 0, 1 }, { 1, 0, 1 } }, speed = 1, duration = 3,
  }
end

-- the kind and its components
local kinds = {}
for _, c in ipairs(uq.components()) do
  if c.kind == "sensor" then kinds[c.name] = true end
end
assert(kinds.noisy and kinds.kalman and kinds.complementary,
       "uq.components() lists the sensors noisy, kalman and complementary")

-- the field, the text and the record
local bare = scenario(nil)
assert(bare.sensor == nil, "a scenario without a sensor has none")
assert(not tostring(bare):find("sensor"), "a scenario without a sensor does not mention one")
local noisy = uq.sensor.noisy { position_std = { 0.02, 0.02, 0.02 }, rate = 50 }
local s = scenario(noisy)
assert(s.sensor == noisy, "s.sensor is the sensor given")
assert(tostring(s):find("sensor noisy", 1, true), "the scenario's text names its sensor: " .. tostring(s))
local run = s:run()
local seen, rx = run:series("seen_rx"), run:series("rx")
-- held at 50 Hz: at the output rate of 100 Hz (t = 0, 0.01, ...), pairs of samples repeat
assert(seen[3] == seen[4] and seen[4] ~= seen[5], "the measurement held between its samples")
local apart = 0
for k = 1, #rx do apart = math.max(apart, math.abs(seen[k] - rx[k])) end
assert(apart > 0.02 and apart < 0.2, "what the controller sees is the position with 0.02 m of noise: " .. apart)

-- bad input, naming the field
check.refused({ "sensor: expected a sensor model", "got controller" }, scenario, uq.controller.pid {})
check.refused({ "position_std", "-1" }, uq.sensor.noisy, { position_std = { -1, 0, 0 } })
check.refused({ "altitude_std", "attitude_std" }, uq.sensor.kalman, { altitude_std = { 1, 1, 1 } })
check.refused({ "rate: expected a rate whose period is a whole number of steps", "300 Hz" },
              function() return scenario(uq.sensor.noisy { rate = 300 }):run() end)

-- noise from each run's stream: the same ensemble on 1 and 2 threads
local outputs = { "rmse_x", "seen_rx" }
local one = s:montecarlo { samples = 6, seed = 5, threads = 1, outputs = outputs }
local two = s:montecarlo { samples = 6, seed = 5, threads = 2, outputs = outputs }
for _, name in ipairs(outputs) do
  local a, b = one:sample(name, 2), two:sample(name, 2)
  for i = 1, 6 do
    assert(a[i] == b[i], string.format("%s of run %d: %.17g on 1 thread, %.17g on 2", name, i, a[i], b[i]))
  end
end
assert(one:sample("rmse_x")[1] ~= one:sample("rmse_x")[2], "runs draw their own noise")

-- a study file of it, and a checkpoint that knows its sensor
local dir = check.tempdir()
assert(one:save(dir .. "/noisy.h5"))
check.same(check.queries(one, dir .. "/a"), check.queries(uq.load(dir .. "/noisy.h5"), dir .. "/b"),
           "the noisy ensemble saved and loaded")
local path = dir .. "/checkpoint.h5"
local first = s:montecarlo { samples = 6, seed = 5, outputs = outputs, checkpoint = path }
assert(first:sample("rmse_x")[4] == one:sample("rmse_x")[4], "a checkpointed ensemble runs the same")
check.refused({ "checkpoint", "was made by another ensemble", "sensor noisy: seed = 2" }, function()
  noisy.seed = 2
  return s:montecarlo { samples = 6, seed = 5, outputs = outputs, checkpoint = path }
end)
noisy.seed = 1
check.refused({ "checkpoint", "was made by another ensemble" }, function()
  return bare:montecarlo { samples = 6, seed = 5, outputs = { "rmse_x" }, checkpoint = path }
end)

-- a bias as a random input: a function of it, which a PCE fits; noise is refused
local biased = scenario(uq.sensor.noisy { position_bias = { uq.uniform(-0.2, 0.2, "bias_x"), 0, 0 } })
local names = {}
for _, input in ipairs(biased:inputs()) do names[#names + 1] = input.name end
assert(table.concat(names, ",") == "bias_x", "the inputs: " .. table.concat(names, ","))
local pce = biased:pce { order = 2, outputs = { "rmse_x" } }
-- a bias b flies the vehicle at -b off the reference: rmse_x grows with |b|
assert(pce:std("rmse_x") > 0.01, "rmse_x varies with the bias")
check.refused({ "noisy: draws its own random numbers", "position_std is not zero" }, function()
  return scenario(uq.sensor.noisy { position_std = { 0.01, 0, 0 },
                                    position_bias = { uq.uniform(-0.2, 0.2), 0, 0 } }):pce { order = 2 }
end)
print("sensors: all checks passed")
