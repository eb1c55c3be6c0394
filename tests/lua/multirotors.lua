-- The multirotor plants in closed loop: the seed's mission (no disturbance,
-- 1 m/s) flown by every layout and preset under mpc and pid, completed with
-- a tracking RMSE per axis below 0.15 m (pid) and 0.45 m (mpc, whose
-- default weights were set for the 0.43 kg AR Drone 2 and track heavier
-- vehicles more loosely); then rotor faults: a hexarotor of PPNNPN spins
-- survives the death of rotor 1 at t = 2 s, a quadrotor does not and the
-- run fails below the floor, a loss of severity 0 is the fault-free run bit
-- for bit, and a stuck rotor holds its speed from the fault on; the
-- saturation stage each step records.

local seed = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 }, { 2, 2, 1 }, { 1, 2, 1 }, { 1, 1, 1 } }

local function fly(plant, controller)
  return uq.scenario { plant = plant, controller = controller, waypoints = seed, speed = 1 }:run()
end

local vehicles = {
  { "quadrotor", {} }, { "quadrotor", { layout = "plus" } },
  { "quadrotor", { preset = "hummingbird" } }, { "quadrotor", { preset = "pelican" } },
  { "quadrotor", { preset = "crazyflie" } },
  { "hexarotor", {} }, { "hexarotor", { layout = "plus" } }, { "hexarotor", { spins = "ppnnpn" } },
  { "hexarotor", { rotor_tilt = 20 } },
  { "octorotor", {} }, { "octorotor", { layout = "plus" } },
  { "octorotor", { layout = "coaxial_x8" } },
}
local bound = { mpc = 0.45, pid = 0.15 }
for _, v in ipairs(vehicles) do
  for _, ctl in ipairs { "mpc", "pid" } do
    local what = v[1] .. " " .. (next(v[2]) and (next(v[2]) .. "=" .. v[2][next(v[2])]) or "default")
    -- the Crazyflie's rotors give 1.43 times its weight: f_max at 0.8 of
    -- that leaves no room for a 30 deg tilt
    local run = fly(uq.plant[v[1]](v[2]), uq.controller[ctl] { f_max_ratio = 1 })
    assert(run.status == "completed", what .. " " .. ctl .. ": " .. tostring(run.reason))
    local m = run:metrics()
    for _, k in ipairs { "rmse_x", "rmse_y", "rmse_z" } do
      assert(m[k] < bound[ctl], string.format("%s %s: %s = %.4f m", what, ctl, k, m[k]))
    end
  end
end

-- a dead rotor 1 from t = 2 s, the controller not told
local dead = { fault = "loss", fault_rotor = 1, fault_severity = 1, fault_time = 2 }
local function with(base, extra)
  local t = {}
  for k, v in pairs(base) do t[k] = v end
  for k, v in pairs(extra) do t[k] = v end
  return t
end
local hex = fly(uq.plant.hexarotor(with(dead, { spins = "ppnnpn" })), uq.controller.pid {})
assert(hex.status == "completed", tostring(hex.reason))
local hm = hex:metrics()
for _, k in ipairs { "rmse_x", "rmse_y", "rmse_z" } do
  assert(hm[k] < 0.25, string.format("hexarotor, rotor 1 dead: %s = %.4f m", k, hm[k]))
end
-- the saturation stage recorded: on the x quadrotor (the seed's loop) 0,
-- or 4 exactly when a rotor command sits at a bound (0 or w_max, a thrust
-- clamped); on the hexarotor the priority's stages 1 to 3 act too
local function stages(run, nrotors, w_max)
  local stage, seen, cmd = run:series("allocation_stage"), {}, {}
  for k = 1, nrotors do cmd[k] = run:series("omega_cmd" .. k) end
  for i = 1, #stage - 1 do -- the last sample's commands are those of no step
    local at_bound = false
    for k = 1, nrotors do
      at_bound = at_bound or cmd[k][i] == 0 or math.abs(cmd[k][i] - w_max) <= 1e-12 * w_max
    end
    seen[stage[i]] = true
    if nrotors == 4 then
      assert((stage[i] == 4) == at_bound, string.format("sample %d: stage %d, a command at a "
                                                        .. "bound: %s", i, stage[i], at_bound))
    end
  end
  return seen
end
local q = uq.plant.quadrotor {}
local seen = stages(fly(q, uq.controller.pid {}), 4, q.w_max)
assert(seen[4] and not (seen[1] or seen[2] or seen[3]), "the seed's loop only clamps")
seen = stages(hex, 6, 838)
assert(seen[1] or seen[2] or seen[3], "the hexarotor's priority acts")
local quad = fly(uq.plant.quadrotor(dead), uq.controller.pid {})
assert(quad.status == "failed" and quad.reason:find("below the floor", 1, true),
       "quadrotor, rotor 1 dead: " .. quad.status .. " " .. tostring(quad.reason))

-- severity 0: every channel of every sample the fault-free run's
local function same(a, b, what)
  local ca, cb = a:channels(), b:channels()
  assert(#a == #b, what .. ": sample counts differ")
  for _, name in ipairs(ca) do
    local x, y = a:series(name), b:series(name)
    for i = 1, #x do
      assert(x[i] == y[i] or (x[i] ~= x[i] and y[i] ~= y[i]),
             string.format("%s: %s[%d] %.17g vs %.17g", what, name, i, x[i], y[i]))
    end
  end
  assert(#ca == #cb, what .. ": channel counts differ")
end
for _, plant in ipairs { "quadrotor", "hexarotor" } do
  local nominal = fly(uq.plant[plant] {}, uq.controller.mpc {})
  local none = fly(uq.plant[plant](with(dead, { fault_severity = 0 })), uq.controller.mpc {})
  same(nominal, none, plant .. " with a loss of severity 0")
end

-- stuck: rotor 2's speed from t = 3 s on is its speed at 3 s (to the
-- step's resolution: the fault acts from the RK4 stage at t >= 3)
local stuck = uq.scenario { plant = uq.plant.hexarotor { fault = "stuck", fault_rotor = 2,
                                                         fault_time = 3 },
                            controller = uq.controller.pid {}, waypoints = seed, speed = 1,
                            output_rate = 1000 }:run()
local t, w2, w3 = stuck:times(), stuck:series("omega2"), stuck:series("omega3")
local held, moved = nil, 0
for i = 1, #t do
  if math.abs(t[i] - 3) < 1e-9 then held = w2[i] end
  if t[i] > 3 then
    assert(w2[i] == held, string.format("omega2 at t = %.3f: %.17g, held %.17g", t[i], w2[i], held))
    moved = math.max(moved, math.abs(w3[i] - w3[i - 1]))
  end
end
assert(held and moved > 0, "rotor 3 keeps moving while rotor 2 is stuck")
print("multirotors: every layout flies the seed's mission; faults as expected")
