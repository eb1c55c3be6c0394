-- mission.lua - the mission's speed and waypoint coordinates take random
-- inputs like any parameter. Checked against the mission's definition (the
-- reference leaves the first point at t = 0 along the path at the speed,
-- and holds at the last point) and the inputs' germs (uniform(a, b) is
-- (a + b)/2 + (b - a)/2 xi, normal(mu, sigma) is mu + sigma xi):
--   * along a straight first segment each sample's reference is speed * t,
--     and a PCE of it has the uniform speed's mean and variance t^2 / 12;
--   * a random coordinate of the last point is the sample's final
--     reference, one of the first point its start, exactly;
--   * the stochastic space lists the mission's inputs after the other
--     parts', named mission.speed and mission.waypoints[i][k];
--   * the scenario reads back what was given; a run flies the nominal
--     mission, whose length / speed + 3 s is every sample's duration;
--   * a sampled speed <= 0 fails its samples alone, with the reason;
--   * a checkpoint of another speed or waypoint is refused.
local check = require "check"
local near, refused = check.near, check.refused
uq.quiet(true)

local function names_of(list)
  local t = {}
  for k, i in ipairs(list) do t[k] = i.name or i end
  return table.concat(t, " ")
end

-- a straight first segment along x at a uniform speed
local v = uq.uniform(0.5, 1.5, "v")
local line = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
                           waypoints = { { 0, 0, 1 }, { 3, 0, 1 } }, speed = v }
assert(rawequal(line.speed, v) and tostring(line.speed) == "uniform(0.5, 1.5) 'v'",
       "speed reads back " .. tostring(line.speed))
assert(line.duration == 3 / 1 + 3, "duration from the nominal speed 1: " .. line.duration)
assert(tostring(line):find("2 waypoints at uniform(0.5, 1.5) 'v' m/s (path 3.0 m)", 1, true),
       tostring(line))
assert(names_of(line:inputs()) == "v", names_of(line:inputs()))
local nominal = line:run()
near(nominal:sample(101).ref_x, 1, 1e-12, "a run flies the nominal speed: ref_x(1 s)")

local mc = line:montecarlo { samples = 8, design = "lhs", seed = 3, outputs = { "ref_x", "ref_y" } }
assert(mc.done == 8 and names_of(mc:inputs()) == "v", tostring(mc))
local times = mc:times()
assert(#times == 601 and times[#times] == line.duration, "every sample on the nominal grid")
local speeds = {}
for i, p in ipairs(mc:points()) do speeds[i] = 1 + 0.5 * p[1] end
for _, t in ipairs { 0.5, 1, 1.5 } do
  for i, x in ipairs(mc:sample("ref_x", t)) do
    near(x, speeds[i] * t, 1e-12, string.format("sample %d: ref_x(%g s) = speed t", i, t))
  end
end
for i, x in ipairs(mc:sample("ref_x", line.duration)) do
  assert(x == 3, string.format("sample %d holds at the last point: %.17g", i, x))
end
for _, y in ipairs(mc:sample("ref_y", 1)) do assert(y == 0, "ref_y stays 0") end
local pce = line:pce { order = 1, outputs = { "ref_x" } }
local mean, var = pce:mean("ref_x", 1), pce:var("ref_x", 1)
near(mean, 1, 1e-9, "PCE mean of ref_x(1 s): the mean speed")
near(var, 1 / 12, 1e-9, "PCE variance of ref_x(1 s): (b - a)^2 / 12")
near(pce:sobol("ref_x", 1).first.v, 1, 1e-9, "the speed explains ref_x")

-- random coordinates: the start is the initial position, the last point
-- the final reference; an input used twice (0.5 * gain) counts once
local gain = uq.uniform(0.9, 1.1, "gain")
local x0, z1 = uq.uniform(-0.2, 0.2), uq.normal(2, 0.1)
local given = { { x0, 0, 1 }, { 1, 0.5 * gain, z1 } }
local moved = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
                            waypoints = given, speed = gain }
given[2][3] = 7 -- the scenario keeps what it was given
local wp = moved.waypoints
assert(rawequal(wp[1][1], x0) and rawequal(wp[2][3], z1) and wp[1][2] == 0 and wp[2][1] == 1,
       "waypoints read back as given")
assert(tostring(wp[2][2]) == "0.5 * uniform(0.9, 1.1) 'gain'", tostring(wp[2][2]))
assert(wp ~= moved.waypoints, "a new table each time")
assert(names_of(moved:inputs()) == "gain mission.waypoints[1][1] mission.waypoints[2][3]",
       names_of(moved:inputs()))
near(moved.duration, math.sqrt(1 + 0.25 + 1) / 1 + 3, 1e-12, "duration of the nominal path")
local end_of = moved:run():final()
assert(end_of.ref_x == 1 and end_of.ref_y == 0.5 and end_of.ref_z == 2, "the nominal end")
local mm = moved:montecarlo { samples = 10, seed = 5,
                              outputs = { "rx", "ref_x", "ref_y", "ref_z" } }
assert(mm.done == 10, tostring(mm))
local last = moved.duration
local rx0, ref_x0 = mm:sample("rx", 0), mm:sample("ref_x", 0)
local fx, fy, fz = mm:sample("ref_x", last), mm:sample("ref_y", last), mm:sample("ref_z", last)
for i, p in ipairs(mm:points()) do
  local g, x, z = 1 + 0.1 * p[1], 0.2 * p[2], 2 + 0.1 * p[3]
  near(rx0[i], x, 1e-15, "sample " .. i .. ": starts at the first point")
  near(ref_x0[i], x, 1e-15, "sample " .. i .. ": ref_x(0)")
  assert(fx[i] == 1, "sample " .. i .. ": final ref_x " .. fx[i])
  near(fy[i], 0.5 * g, 1e-15, "sample " .. i .. ": final ref_y = 0.5 gain")
  near(fz[i], z, 1e-15, "sample " .. i .. ": final ref_z = z1")
end

-- the order of the stochastic space: plant, controller, disturbances, then
-- the mission (speed, then the points' coordinates); an input of another
-- part used in the mission keeps its first place
local mixed = uq.scenario {
  plant = uq.plant.quadrotor { mass = uq.normal(0.429, 0.01), k_w = gain },
  controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05), 0.2, 0.2 } },
  waypoints = { { 0, uq.uniform(-0.1, 0.1), 0 }, { 1, 0, 1 }, { 1, 0.3 * gain, uq.normal(2, 0.1) } },
  speed = uq.normal(1, 0.1) }
local want = "quadrotor.mass gain sine_gust.amplitude[1] mission.speed mission.waypoints[1][2] " ..
             "mission.waypoints[3][3]"
assert(names_of(mixed:inputs()) == want, names_of(mixed:inputs()))
local p = mixed:pce { order = 1, samples = 14, outputs = { "ref_z" } }
assert(p.done == 14 and names_of(p:inputs()) == want, tostring(p))

-- a sampled speed <= 0 fails its samples only: uniform(-0.5, 1.5) is <= 0
-- below germ -0.5, the first 2 of the 8 strata of a Latin hypercube
local slow = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
                           waypoints = { { 0, 0, 1 }, { 1, 0, 1 } }, speed = uq.uniform(-0.5, 1.5) }
assert(slow.duration == 1 / 0.5 + 3, "nominal speed 0.5: " .. slow.duration)
local ms = slow:montecarlo { samples = 8, design = "lhs", seed = 2, outputs = { "ref_x" } }
local failures = ms:failures()
assert(#failures == 2 and ms.done == 6, tostring(ms))
for _, f in ipairs(failures) do
  assert(f.reason:find("mission: speed: expected a number > 0 m/s, got -", 1, true), f.reason)
end
local half = ms:sample("ref_x", 0.5)
for i, q in ipairs(ms:points()) do
  assert(q[1] > -0.5, "a done sample has a positive speed")
  near(half[i], 0.5 * (0.5 + q[1]), 1e-12, "done sample " .. i .. ": ref_x(0.5 s) = speed / 2")
end

-- what is refused, saying why
local function scenario(t)
  t.plant, t.controller = t.plant or uq.plant.quadrotor {}, uq.controller.pid {}
  return uq.scenario(t)
end
refused({ "scenario: speed: expected a number > 0 m/s, got 0 (its random inputs at their "
          .. "nominal values)" }, scenario,
        { waypoints = { { 0, 0, 0 }, { 1, 0, 0 } }, speed = uq.uniform(-1, 1) })
refused({ "scenario: waypoints: expected a path of positive length, got 0 m (its random inputs "
          .. "at their nominal values)" }, scenario,
        { waypoints = { { 0, 0, 0 }, { 0, 0, uq.uniform(-1, 1) } }, speed = 1 })
refused({ "scenario: speed: expected a number > 0 m/s or a random input, got string" }, scenario,
        { waypoints = { { 0, 0, 0 }, { 1, 0, 0 } }, speed = "fast" })
refused({ "scenario: waypoints[2][1]: expected a number or a random input, got table" }, scenario,
        { waypoints = { { 0, 0, 0 }, { {}, 0, 0 } }, speed = 1 })

-- a checkpoint of another nominal speed or waypoint is refused, though
-- the settings (the duration given) are the same
local dir = check.tempdir()
local heavy = uq.plant.quadrotor { mass = uq.normal(0.429, 0.01) }
local function checkpointed(speed, z)
  return scenario { plant = heavy, waypoints = { { 0, 0, 1 }, { 1, 0, z } }, speed = speed,
                    duration = 3 }
    :montecarlo { samples = 6, seed = 4, outputs = { "rx" }, checkpoint = dir .. "/c.h5" }
end
local first = checkpointed(1, 1)
local again = checkpointed(1, 1)
check.same(again:sample("rx", 1), first:sample("rx", 1), "resumed from its checkpoint")
refused({ "checkpoint", "was made by another ensemble",
          "here 'mission: speed = 1.25', there 'mission: speed = 1'" }, checkpointed, 1.25, 1)
refused({ "checkpoint", "was made by another ensemble",
          "here 'mission: waypoints = 0 0 1 1 0 1.5', there 'mission: waypoints = 0 0 1 1 0 1'" },
        checkpointed, 1, 1.5)
os.execute("rm -rf " .. dir)
print("mission: random speed and waypoints, their inputs, failures and checkpoints; all checks passed")
