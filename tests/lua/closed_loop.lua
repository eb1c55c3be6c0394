-- The seed's mission in closed loop, no disturbance, v = 1 m/s, phi_max = 30
-- deg: tracking within 0.1 m (mpc) and 0.15 m (pid); at every controller step
-- the thrust vector in the inscribed pyramid and f_min <= F <= f_max, with
-- the limits worked out here from the vehicle; the vehicle's tilt within
-- phi_max; the metrics equal to what the record gives.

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

-- IADU(phi_cmd) from the record (every step) equals the metric
local pc, iadu = run:series("phi_cmd"), 0
for i = 2, #pc do iadu = iadu + math.abs(pc[i] - pc[i - 1]) end
assert(math.abs(iadu / rad - m.iadu_phi) < 1e-9, iadu / rad .. " vs " .. m.iadu_phi)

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
