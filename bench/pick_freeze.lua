-- pick_freeze.lua - the cost of Sobol indices by pick-freeze on a Lua
-- function (Ishigami, 3 inputs): 10^5 evaluations (n = 20 000 rows), with
-- and without the 200-replicate bootstrap, against the cost of those
-- evaluations alone (uq.montecarlo of 10^5 samples). Medians of 5.
local pi = math.pi
local function ishigami(x1, x2, x3)
  return math.sin(x1) + 7 * math.sin(x2) ^ 2 + 0.1 * x3 ^ 4 * math.sin(x1)
end
local inputs = { uq.uniform(-pi, pi, "x1"), uq.uniform(-pi, pi, "x2"), uq.uniform(-pi, pi, "x3") }
local function median(f)
  local t = {}
  for r = 1, 5 do
    local t0 = uq.clock()
    f()
    t[r] = uq.clock() - t0
  end
  table.sort(t)
  return t[3]
end
local alone = median(function() uq.montecarlo(ishigami, inputs, { samples = 100000 }) end)
local bare = median(function() uq.sobol(ishigami, inputs, { samples = 20000, bootstrap = 0 }) end)
local boot = median(function() uq.sobol(ishigami, inputs, { samples = 20000 }) end)
print(string.format("pick-freeze, 10^5 evaluations: evaluations alone %.3f s; indices %.3f s "
                    .. "(%.2fx); with the bootstrap %.3f s (%.2fx)", alone, bare, bare / alone,
                    boot, boot / alone))
