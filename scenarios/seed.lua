-- seed.lua - the seed paper's study, shared by the paper_*.lua scenarios:
-- its mission, its six-germ gust (Eq. 27), its published figures, and the
-- command-line conventions of the scenario files (words like "quick",
-- settings like "out=DIR" or "variant=seed").
local seed = {}

seed.waypoints = { { 1, 1, 0 }, { 1, 1, 1 }, { 2, 1, 1 }, { 2, 2, 1 }, { 1, 2, 1 }, { 1, 1, 1 } }

-- Table 2 of the seed: v [m/s], phi_max [deg], RMSE(r_x), RMSE(r_y), RMSE(r_z) [m],
-- IADU(phi) [deg], IADU(F) [N]
seed.table2 = {
  { 0.5, 10, 0.2793, 0.3582, 0.0705, 35.0596, 8.2690 },
  { 0.5, 20, 0.2610, 0.3300, 0.0704, 41.9833, 8.9152 },
  { 0.5, 30, 0.2645, 0.3322, 0.0704, 43.2785, 7.9985 },
  { 1.0, 10, 0.6421, 0.6933, 0.1242, 27.9384, 8.4848 },
  { 1.0, 20, 0.5557, 0.6195, 0.1234, 48.9406, 8.5728 },
  { 1.0, 30, 0.5479, 0.6076, 0.1233, 43.6553, 8.4185 },
  { 2.0, 10, 0.7476, 0.6696, 0.2167, 27.5862, 9.7214 },
  { 2.0, 20, 0.6777, 0.6573, 0.2156, 75.2982, 9.1662 },
  { 2.0, 30, 0.6616, 0.6512, 0.2150, 98.7541, 9.0742 },
}
seed.metrics = { "rmse_x", "rmse_y", "rmse_z", "iadu_phi", "iadu_thrust" }
seed.metric_labels = { "RMSE(r_x) [m]", "RMSE(r_y) [m]", "RMSE(r_z) [m]", "IADU(phi) [deg]",
                       "IADU(F) [N]" }

-- Table 3 of the seed (MATLAB/Simulink): seconds for PCE and for Monte Carlo
seed.cost = { pce = 255, mc = 6035 }

-- Whether the shell runs under the sanitizers (MAVUQ_SANITIZED, which the
-- test suite sets there): the quick modes then check with half their
-- Monte Carlo runs, each run being several times dearer.
seed.sanitized = os.getenv("MAVUQ_SANITIZED") ~= nil

-- The word `word` among the script's arguments.
function seed.flag(word)
  for _, a in ipairs(arg or {}) do
    if a == word then return true end
  end
  return false
end

-- The value of a `key=value` argument, or default.
function seed.setting(key, default)
  for _, a in ipairs(arg or {}) do
    local k, v = a:match("^([%w_]+)=(.*)$")
    if k == key then return v end
  end
  return default
end

-- The output directory (out=DIR, default "results"), created if needed.
function seed.out_dir()
  local dir = seed.setting("out", "results")
  os.execute("mkdir -p '" .. dir:gsub("'", "'\\''") .. "'")
  return dir
end

-- The six standard-normal germs xi1..xi6 of Eq. 27.
function seed.germs()
  local xi = {}
  for k = 1, 6 do xi[k] = uq.normal(0, 1, "xi" .. k) end
  return xi
end

-- The seed's random gust, Eq. 27: F_i = a_i sin(w_i t) with amplitudes
-- a_i = 0.2 + 0.1 xi and angular frequencies w_i = pi + 0.3 xi of the
-- germs xi1..xi6. Variant "corrected" (default): the amplitudes take
-- xi1, xi2, xi3 and the frequencies xi4, xi5, xi6. Variant "seed", Eq. 27
-- as printed: the frequencies take xi3, xi4, xi6, so xi3 drives both the z
-- amplitude and the x frequency, and xi5 is left out (five inputs).
function seed.gust(variant)
  local xi = seed.germs()
  local w = ({ corrected = { 4, 5, 6 }, seed = { 3, 4, 6 } })[variant or "corrected"]
  assert(w, "variant: expected 'corrected' or 'seed', got " .. tostring(variant))
  local amplitude, frequency = {}, {}
  for i = 1, 3 do
    amplitude[i] = 0.2 + 0.1 * xi[i]
    frequency[i] = math.pi + 0.3 * xi[w[i]]
  end
  return uq.disturbance.sine_gust { amplitude = amplitude, frequency = frequency }
end

-- The seed's scenario at speed v [m/s] and tilt bound phi_max [deg], with
-- its random gust (variant "corrected" by default, or "seed"), flown by the
-- MPC of DESIGN section 5 or, given a preset's name, by that preset's.
function seed.scenario(v, phi_max, variant, preset)
  return uq.scenario {
    plant = uq.plant.quadrotor { preset = "ardrone2" },
    controller = uq.controller.mpc { phi_max = phi_max, preset = preset },
    disturbance = seed.gust(variant),
    waypoints = seed.waypoints,
    speed = v,
  }
end

-- The orders of a total-degree PCE in d inputs that `runs` runs fit with at
-- least two runs a term (s:pce's default: twice the number of terms): a
-- regression closer to interpolation has terms the runs cannot pin down.
function seed.orders_for(d, runs)
  local orders, terms = {}, d + 1 -- terms = binomial(order + d, d)
  while 2 * terms <= runs do
    orders[#orders + 1] = #orders + 1
    terms = terms * (#orders + 1 + d) // (#orders + 1)
  end
  return orders
end

-- Whether ours lies within 25 % of the seed's value theirs.
function seed.within_25(ours, theirs)
  return math.abs(ours / theirs - 1) <= 0.25
end

-- The PCE of result r's samples whose order (among `orders`) has the
-- smallest mean leave-one-out error over the outputs `names`; returns it,
-- its order and that error.
function seed.best_order(r, orders, names)
  local best, best_order, best_loo
  for _, order in ipairs(orders) do
    local ok, p = pcall(r.refit, r, { order = order })
    if ok then
      local loo = 0
      for _, name in ipairs(names) do loo = loo + p:loo(name) / #names end
      if not best_loo or loo < best_loo then best, best_order, best_loo = p, order, loo end
    end
  end
  return best, best_order, best_loo
end

-- A tuned sparse PCE that holds over the seed's whole mission, which
-- bench/sparse_accuracy.lua measures beside the default method auto:
-- orthogonal matching pursuit over the candidates of degree up to 10 with
-- the hyperbolic truncation q = 0.6, the normal germs mapped to uniform
-- ones, so that the expansion is bounded where no run is.
seed.sparse_options = { method = "omp", max_order = 10, q = 0.6, transform = "uniform" }

-- The share of the output times t > 0 of series name at which result r's
-- mean and std are both within 3 standard errors of the Monte Carlo result
-- mc's, and the shares for the mean and for the std alone.
function seed.share_within(r, mc, name)
  local pm, ps = r:mean(name), r:std(name)
  local mm, mse = mc:mean(name)
  local ms, sse = mc:std(name)
  local both, mean, std = 0, 0, 0
  for k = 2, #pm do
    local m_ok = math.abs(pm[k] - mm[k]) <= 3 * mse[k]
    local s_ok = math.abs(ps[k] - ms[k]) <= 3 * sse[k]
    if m_ok then mean = mean + 1 end
    if s_ok then std = std + 1 end
    if m_ok and s_ok then both = both + 1 end
  end
  local n = #pm - 1
  return both / n, mean / n, std / n
end

-- Stop the script with a message when a self-check fails.
function seed.check(ok, message)
  if not ok then error("self-check failed: " .. message, 2) end
end

-- Check that the file at path exists and is not empty; with a header,
-- that its first line starts with it. Returns its number of lines.
function seed.check_file(path, header)
  local f = io.open(path, "rb")
  seed.check(f, "no file " .. path)
  local first = f:read("l")
  local lines = first and 1 or 0
  for _ in f:lines() do lines = lines + 1 end
  f:close()
  seed.check(first and #first > 0, path .. " is empty")
  seed.check(not header or first:sub(1, #header) == header,
             string.format("%s starts with %q, expected %q", path, first:sub(1, 60), header or ""))
  return lines
end

return seed
