-- headings.lua - a mission with a heading at each waypoint (headings, deg),
-- checked from Lua:
--   * the seed's square at 1 m/s, turning 0, 0, 90, 180, 270, 360 degrees
--     (one way round: the angles taken as given), flown by the MPC and the
--     PID along segments and minimum-snap polynomials: the vehicle's psi
--     follows ref_psi (largest and RMS error printed, bounded), and the
--     position RMSE is within 2 % of the same flight without headings;
--   * the same turns on the hexarotor (the allocation's loop) at 0.5 m/s
--     along minimum-snap polynomials: psi within 0.01 rad of ref_psi, the
--     position RMSE within 2 % of the flight without headings;
--   * the record: ref_psi (and ref_psi_rate on minimum snap, the central
--     difference of ref_psi), psi_cmd = yaw + ref_psi, and ref_psi at each
--     waypoint's time its heading; without headings no heading channel and
--     psi_cmd the yaw parameter throughout;
--   * a Lua-defined controller's reference holds psi and psi_rate, the
--     recorded ref_psi and ref_psi_rate, only when the mission has headings;
--   * s.headings reads back as given; an ensemble over a random heading
--     turns each sample to its own last heading;
--   * bad input named: a count other than one per waypoint, a non-number,
--     a non-table, headings without waypoints.
local check = require "check"
local near, refused = check.near, check.refused
uq.quiet(true)

local square = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 }, { 2, 2, 1 }, { 1, 2, 1 }, { 1, 1, 1 } }
local turns = { 0, 0, 90, 180, 270, 360 }
local function flight(controller, path, headings)
  return uq.scenario { plant = uq.plant.quadrotor { preset = "ardrone2" },
                       controller = controller, waypoints = square, speed = 1, path = path,
                       headings = headings }
end
local function rmse(run)
  local m = run:metrics()
  return math.sqrt(m.rmse_x ^ 2 + m.rmse_y ^ 2 + m.rmse_z ^ 2)
end

local controllers = {
  mpc = function() return uq.controller.mpc { input_reference = "trajectory" } end,
  pid = function() return uq.controller.pid { yaw = 10 } end,
}
for _, name in ipairs { "mpc", "pid" } do
  for _, path in ipairs { "segments", "minimum_snap" } do
    local plain = flight(controllers[name](), path):run()
    local turned_s = flight(controllers[name](), path, turns)
    local turned = turned_s:run()
    assert(turned.status == "completed", turned.reason)
    local psi, ref, cmd = turned:series("psi"), turned:series("ref_psi"), turned:series("psi_cmd")
    local offset = math.rad(turned_s.controller.yaw)
    local worst, sum = 0, 0
    for i = 1, #psi do
      local e = math.abs(psi[i] - offset - ref[i])
      worst, sum = math.max(worst, e), sum + e * e
      near(cmd[i], offset + ref[i], 1e-15, "psi_cmd = yaw + ref_psi")
    end
    local rms = math.sqrt(sum / #psi)
    local ep, et = rmse(plain), rmse(turned)
    print(string.format("%s, %s: psi - (yaw + ref_psi) largest %.4f rad, RMS %.4f rad; position "
                        .. "RMSE %.5f m with headings, %.5f m without", name, path, worst, rms,
                        et, ep))
    assert(worst < 0.25 and rms < 0.1, "psi follows its reference: " .. worst .. ", " .. rms)
    assert(math.abs(et - ep) < 0.02 * ep, "position tracking as without headings")
    -- the final heading: one way round to 360 degrees (not back to 0)
    near(psi[#psi], offset + 2 * math.pi, 0.02, "the last heading reached the long way round")
    local names = {}
    for _, c in ipairs(turned:channels()) do names[c] = true end
    assert(names.ref_psi and ((names.ref_psi_rate or false) == (path == "minimum_snap")),
           path .. " channels")
    local step = turned:sample(2).t - turned:sample(1).t
    for k, h in ipairs(turns) do -- waypoint k at t = k - 1 s
      near(turned:sample(math.floor((k - 1) / step + 0.5) + 1).ref_psi, math.rad(h), 1e-9,
           path .. ": the heading at waypoint " .. k)
    end
    if path == "minimum_snap" then
      for _, t in ipairs { 0.73, 1.5, 2.26, 3.9 } do
        local i = math.floor(t / step + 0.5) + 1
        local a, b, c = turned:sample(i - 1), turned:sample(i), turned:sample(i + 1)
        near(b.ref_psi_rate, (c.ref_psi - a.ref_psi) / (2 * step), 1e-3,
             "ref_psi_rate at " .. t .. " s: the central difference of ref_psi")
      end
    end
    local plain_names = {}
    for _, c in ipairs(plain:channels()) do plain_names[c] = true end
    assert(not plain_names.ref_psi and not plain_names.ref_psi_rate, "no heading without headings")
    for _, v in ipairs(plain:series("psi_cmd")) do
      assert(v == offset, "without headings psi_cmd is the yaw parameter: " .. v)
    end
  end
end

-- a yaw held at 90 or -135 degrees without headings flies the square
-- within 10% of its position RMSE at yaw 0 (the attitude errors turned into
-- the body frame whenever the yaw command is not 0; at 0 the seed's loop;
-- the seed's loop at yaw 90 made it 3.7 times larger: its roll and pitch
-- errors drove the wrong axes)
for _, name in ipairs { "mpc", "pid" } do
  local function held(yaw)
    return uq.simulate { plant = uq.plant.quadrotor {},
                         controller = uq.controller[name] { yaw = yaw }, waypoints = square,
                         speed = 1 }
  end
  local level = rmse(held(0))
  for _, yaw in ipairs { 90, -135 } do
    local run = held(yaw)
    assert(run.status == "completed", run.reason)
    local e = rmse(run)
    print(string.format("%s, yaw held at %d deg: position RMSE %.5f m, %.5f m at yaw 0", name,
                        yaw, e, level))
    assert(math.abs(e - level) < 0.1 * level, name .. ": yaw " .. yaw .. " tracks as yaw 0")
    near(run:final().psi, math.rad(yaw), 0.01, name .. ": the yaw held")
  end
end

-- the hexarotor, slower: at 1 m/s these turns ask more yaw torque than its
-- rotors give beside the thrust vector, which the allocation keeps first
local function hexarotor(headings)
  return uq.simulate { plant = uq.plant.hexarotor {},
                       controller = uq.controller.mpc { input_reference = "trajectory" },
                       waypoints = square, speed = 0.5, path = "minimum_snap",
                       headings = headings }
end
local hex, hex_plain = hexarotor(turns), hexarotor(nil)
local psi, ref, worst = hex:series("psi"), hex:series("ref_psi"), 0
for i = 1, #psi do worst = math.max(worst, math.abs(psi[i] - ref[i])) end
print(string.format("hexarotor, minimum_snap at 0.5 m/s: psi - ref_psi largest %.4f rad; "
                    .. "position RMSE %.5f m with headings, %.5f m without", worst, rmse(hex),
                    rmse(hex_plain)))
assert(worst < 0.01, "the hexarotor's psi follows its reference: " .. worst)
assert(math.abs(rmse(hex) - rmse(hex_plain)) < 0.02 * rmse(hex_plain), "hexarotor's position")

-- a Lua-defined controller sees the heading in its reference: what it saw
-- is the recorded ref_psi at those times (and nothing without headings)
local seen = {}
local hover = uq.controller.define {
  name = "hover_seeing", doc = "holds the hover thrust, keeps the headings it is given",
  commands = "thrust", period = 0.01,
  update = function(t, state, reference, p, vehicle)
    seen[#seen + 1] = { t, reference.psi, reference.psi_rate }
    return 0, 0, vehicle.mass * vehicle.g
  end }
local lua_run = flight(hover {}, "minimum_snap", turns):run()
assert(#seen > 100, "updates seen: " .. #seen)
local lua_step = lua_run:sample(2).t - lua_run:sample(1).t
for k = 1, #seen, 37 do
  local t, psi, rate = seen[k][1], seen[k][2], seen[k][3]
  local row = lua_run:sample(math.floor(t / lua_step + 0.5) + 1)
  near(psi, row.ref_psi, 1e-15, "reference.psi at " .. t .. " s")
  near(rate, row.ref_psi_rate, 1e-15, "reference.psi_rate at " .. t .. " s")
end
seen = {}
flight(hover {}, "minimum_snap"):run()
assert(#seen > 100 and seen[1][2] == nil, "no reference.psi without headings")

-- read back, and random headings: each sample turns to its own last one
local h = uq.uniform(60, 120, "h")
local random = uq.scenario {
  plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  waypoints = { { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 } }, speed = 1, headings = { 0, 45, h } }
local back = random.headings
assert(#back == 3 and back[1] == 0 and back[2] == 45 and back[3] == h, "headings as given")
assert(flight(controllers.pid()).headings == nil, "no headings: nil")
local ens = random:montecarlo { samples = 4, seed = 2, outputs = { "ref_psi", "psi" } }
assert(ens.done == 4, tostring(ens))
local inputs = random:inputs()
assert(#inputs == 1 and inputs[1].name == "h", "the heading is the random input")
local final_ref, final_psi = ens:sample("ref_psi", random.duration), ens:sample("psi", random.duration)
for i, y in ipairs(final_ref) do
  near(y, math.rad(90 + 30 * ens:points()[i][1]), 1e-15, "sample " .. i .. ": its last heading")
  near(final_psi[i], y, 0.01, "sample " .. i .. ": the vehicle turned to it")
end

-- bad input
local function scenario(fields)
  local t = { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {} }
  for k, v in pairs(fields) do t[k] = v end
  return function() return uq.scenario(t) end
end
refused({ "headings: expected one angle (deg) per waypoint, 6, got 4" },
        scenario { waypoints = square, speed = 1, headings = { 0, 90, 180, 270 } })
refused({ "headings[2]: expected a number (deg) or a random input, got string" },
        scenario { waypoints = square, speed = 1, headings = { 0, "east", 0, 0, 0, 0 } })
refused({ "headings: expected a list of angles (deg), one per waypoint, got number" },
        scenario { waypoints = square, speed = 1, headings = 90 })
refused({ "headings: given without waypoints" }, scenario { headings = { 0 }, duration = 1 })
print("headings: all checks passed")
