-- The seed's mission in closed loop, no disturbance, v = 1 m/s, phi_max = 30
-- deg: tracking within 0.1 m (mpc) and 0.15 m (pid); at every controller step
-- the thrust vector in the inscribed pyramid and f_min <= F <= f_max, with
-- the limits worked out here from the vehicle; the vehicle's tilt within
-- phi_max; the metrics equal to what the record gives; a hover start; the
-- MPC's preview.

local seed = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 }, { 2, 2, 1 }, { 1, 2, 1 }, { 1, 1, 1 } }
local q = uq.plant.quadrotor {}
local phi_max = 30

local function fly(controller, rate)
  local s = uq.scenario { plant = q, controller = controller, waypoints = seed, speed = 1,
                          output_rate = rate }
  local run = s:run()
  assert(run.status == "completed", run.reason)
  return s, run
end

-- mpc, recorded at every integration step
local s, run = fly(uq.controller.mpc { phi_max = phi_max }, 1000)
assert(s.duration == 5 / 1 + 3, "default duration is path / speed + 3 s, got " .. s.duration)
assert(math.abs(run.t_end - 8) < 1e-9, run.t_end)
local m = run:metrics()
for _, k in ipairs { "rmse_x", "rmse_y", "rmse_z" } do
  assert(m[k] <= 0.1, string.format("mpc %s = %.4f m > 0.1 m", k, m[k]))
end

local rad = math.pi / 180
local f_max = 0.8 * 4 * q.k_f * q.w_max ^ 2
local f_min = 0.1 * q.mass * q.g
local kappa = math.tan(phi_max * rad) * math.cos(math.pi / 4)
local fx, fy, fz = run:series("fx_cmd"), run:series("fy_cmd"), run:series("fz_cmd")
local F, phi, theta = run:series("thrust_cmd"), run:series("phi"), run:series("theta")
local tol = 1e-9
for i = 1, #run do
  for j = 0, 3 do -- the four faces, normals at azimuths 0, 90, 180, 270 deg
    local b = 2 * math.pi * j / 4
    local lhs = math.cos(b) * fx[i] + math.sin(b) * fy[i]
    assert(lhs <= kappa * fz[i] + tol, string.format("face %d violated at sample %d", j, i))
  end
  assert(fz[i] <= f_max * math.cos(phi_max * rad) + tol, "cap violated at sample " .. i)
  assert(fz[i] >= f_min - tol, "floor violated at sample " .. i)
  assert(F[i] >= f_min - tol and F[i] <= f_max + tol, "thrust out of [f_min, f_max]")
  local tilt = math.acos(math.cos(phi[i]) * math.cos(theta[i]))
  assert(tilt <= phi_max * rad, string.format("tilt %.3f deg at sample %d", tilt / rad, i))
end

-- IADU(phi_cmd) and IADU(F) from the record (every step) equal the
-- metrics, and max_thrust its largest thrust command: the commands that
-- act, every recorded one but the last (the update at t = duration, which
-- no step follows)
local pc, F_cmd, iadu, iadu_f, largest = run:series("phi_cmd"), run:series("thrust_cmd"), 0, 0, 0
for i = 2, #pc - 1 do
  iadu = iadu + math.abs(pc[i] - pc[i - 1])
  iadu_f = iadu_f + math.abs(F_cmd[i] - F_cmd[i - 1])
end
for i = 1, #F_cmd - 1 do largest = math.max(largest, F_cmd[i]) end
assert(math.abs(iadu / rad - m.iadu_phi) < 1e-9, iadu / rad .. " vs " .. m.iadu_phi)
assert(math.abs(iadu_f - m.iadu_thrust) < 1e-9, iadu_f .. " vs " .. m.iadu_thrust)
assert(largest == m.max_thrust, largest .. " vs " .. m.max_thrust)
assert(F_cmd[#F_cmd] ~= F_cmd[#F_cmd - 1], "the last update changes the command (so it counts)")

-- a mission starts in hover trim: the rotors at sqrt(m g / (4 k_f)), so
-- that the vertical acceleration 4 k_f w^2 / m - g is 0 at t = 0, for a
-- random mass too; a take-off from the ground with floor = 0 flies
local w0 = run:series("omega1")[1]
local a_z = 4 * q.k_f * w0 ^ 2 / q.mass - q.g
assert(math.abs(a_z) < 1e-9, "a_z(0) = " .. a_z)
local heavy = uq.scenario { plant = uq.plant.quadrotor { mass = uq.uniform(0.35, 0.55, "m") },
                            controller = uq.controller.mpc {}, waypoints = seed, speed = 1,
                            duration = 0.5 }
local mc = heavy:montecarlo { samples = 8, outputs = { "omega1" }, seed = 3 }
local omega0 = mc:sample("omega1", 0)
for i, p in ipairs(mc:points()) do
  local mass = 0.45 + 0.1 * p[1] -- the uniform germ on [-1, 1]
  local want = math.sqrt(mass * q.g / (4 * q.k_f))
  assert(math.abs(omega0[i] - want) < 1e-9 * want, string.format("sample %d: %g vs %g", i,
                                                                  omega0[i], want))
end
local takeoff = uq.scenario { plant = q, controller = uq.controller.mpc {}, floor = 0,
                              waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 0.5 }:run()
assert(takeoff.status == "completed", "take-off: " .. tostring(takeoff.reason))

-- RMSE from the 100 Hz record equals the metric; the reference is the path
_, run = fly(uq.controller.mpc { phi_max = phi_max }, 100)
local rx, refx, t = run:series("rx"), run:series("ref_x"), run:times()
local sum = 0
for i = 1, #rx do sum = sum + (rx[i] - refx[i]) ^ 2 end
assert(math.abs(math.sqrt(sum / #rx) - run:metrics().rmse_x) < 1e-12, "rmse_x from the record")
local at = run:sample(251) -- t = 2.5 s: 2.5 m along the path
assert(math.abs(at.t - 2.5) < 1e-12 and math.abs(at.ref_x - 2) < 1e-12 and
       math.abs(at.ref_y - 1.5) < 1e-12 and at.ref_z == 1, "reference at 2.5 s")

-- CSV export of chosen columns
local path = os.tmpname()
run:write_csv(path, { "rx", "ref_x", "thrust_cmd" })
local lines = {}
for line in io.lines(path) do lines[#lines + 1] = line end
os.remove(path)
assert(lines[1] == "t,rx,ref_x,thrust_cmd", lines[1])
assert(#lines == #run + 1, "one line per sample")
local t1, x1 = lines[2]:match("^([^,]+),([^,]+),")
assert(tonumber(t1) == 0 and math.abs(tonumber(x1) - 1) < 1e-12, lines[2])

-- pid flies the mission too
_, run = fly(uq.controller.pid { phi_max = phi_max }, 100)
m = run:metrics()
for _, k in ipairs { "rmse_x", "rmse_y", "rmse_z" } do
  assert(m[k] <= 0.15, string.format("pid %s = %.4f m > 0.15 m", k, m[k]))
end
print(string.format("closed_loop.lua: mpc and pid fly the mission; all checks passed"))

-- the MPC's preview: "hold" aims at the reference point of now over the
-- whole horizon (a setpoint MPC), so on the climb it lags the reference more
-- than the trajectory's preview does, more so the faster the reference
-- moves; "hold_velocity" (the point and its velocity held) lies between
local function climb_lag(preview, v)
  local r = uq.scenario { plant = q, controller = uq.controller.mpc { preview = preview },
                          waypoints = seed, speed = v, output_rate = 100 }:run()
  local t, rz, ref = r:times(), r:series("rz"), r:series("ref_z")
  local lag, n = 0, 0
  for i = 1, #t do
    if t[i] > 0.1 and t[i] < 1 / v then lag, n = lag + ref[i] - rz[i], n + 1 end
  end
  return lag / n, r:metrics().rmse_x
end
local lags, rmses = {}, {}
for _, v in ipairs { 0.5, 2 } do
  for _, p in ipairs { "trajectory", "hold", "hold_velocity" } do
    lags[p .. v], rmses[p .. v] = climb_lag(p, v)
  end
  assert(lags["hold" .. v] > lags["hold_velocity" .. v] and
         lags["hold_velocity" .. v] > lags["trajectory" .. v],
         string.format("v = %g: lags %.4f, %.4f, %.4f", v, lags["hold" .. v],
                       lags["hold_velocity" .. v], lags["trajectory" .. v]))
end
assert(lags.hold2 > lags["hold0.5"] and rmses.hold2 > rmses["hold0.5"],
       string.format("hold: lag %.4f -> %.4f, RMSE(r_x) %.4f -> %.4f as v goes 0.5 -> 2",
                     lags["hold0.5"], lags.hold2, rmses["hold0.5"], rmses.hold2))
