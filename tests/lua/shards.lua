-- shards.lua - ensembles split into shards for job arrays: a script run as
-- `mavuq --shard i/3` for i = 1, 2, 3 (three processes) saves each of its
-- ensembles' shards, and uq.merge (or `mavuq --merge`) makes of them the
-- result one process makes, every query identical bit for bit: a PCE of a
-- scenario with correlated inputs (the fit made at the merge), a Monte
-- Carlo of a scenario whose Lua disturbance fails some samples, and a Monte
-- Carlo of a Lua function. Merging shards of other ensembles, or of another
-- split, is refused; a missing shard leaves pending samples and no fit;
-- s:sobol is refused in a shard, as is a bad --shard.
local check = require "check"
local same, queries, refused = check.same, check.queries, check.refused
uq.quiet(true)
local mavuq = assert(arg[-1], "the program's path")
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir -p " .. dir))

local script = [[
uq.quiet(true)
local a, b = uq.correlate({ uq.normal(0.2, 0.05, "ax"), uq.uniform(0.1, 0.3, "ay") },
                          { { 1, 0.3 }, { 0.3, 1 } })
local s = uq.scenario {
  plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { a, b, 0.2 } },
  waypoints = { { 0, 0, 0 }, { 0.2, 0, 0.1 } }, speed = 1 }
pce = s:pce { order = 2, samples = 31, outputs = { "rx", "ry" } }
mc = require("check").flaky_scenario():montecarlo { samples = 40, seed = 4, outputs = { "rx" } }
fmc = uq.montecarlo(function(x, y) return { x * y, x - y } end, { a, b }, { samples = 50 })
]]
local path = dir .. "/study.lua"
local f = assert(io.open(path, "w"))
f:write(script)
f:close()

local function shell(command)
  return os.execute("cd " .. dir .. " && " .. command .. " 2>" .. dir .. "/stderr")
end
for i = 1, 3 do
  assert(shell(string.format("%q --shard %d/3 study.lua >/dev/null", mavuq, i)), "shard " .. i)
end
local err = check.read(dir .. "/stderr")
assert(err:find("uq.montecarlo: shard 3/3: samples 34..50 of 50 saved to shard3of3.3.h5", 1, true),
       "the shard says what it saved: " .. err)

assert(load(script, "@study.lua"))() -- the same ensembles in this one process, the same chunk name
local function shards(k, list)
  local files = {}
  for _, i in ipairs(list or { 1, 2, 3 }) do
    files[#files + 1] = string.format("%s/shard%dof3.%d.h5", dir, i, k)
  end
  return files
end
local merged = { uq.merge(shards(1)), uq.merge(shards(2, { 3, 1, 2 })), uq.merge(shards(3)) }
assert(merged[1].kind == "pce" and #merged[2]:failures() > 0, "a fit and failures")
for k, one in ipairs { pce, mc, fmc } do
  same(queries(one, dir .. "/one" .. k), queries(merged[k], dir .. "/merged" .. k),
       "ensemble " .. k)
end

-- mavuq --merge writes the merged study
assert(shell(string.format("%q --merge whole.h5 %s >/dev/null", mavuq,
                           table.concat(shards(1), " "))), "mavuq --merge")
same(queries(pce, dir .. "/one"), queries(uq.load(dir .. "/whole.h5"), dir .. "/cli"), "--merge")

-- what is refused
refused({ "uq.merge", "a shard of another ensemble (it asks for another fit)" }, uq.merge,
        { shards(1)[1], shards(2)[2] })
refused({ "uq.merge", "not of one design" }, uq.merge, { shards(2)[1], shards(3)[2] })
local partial = uq.merge(shards(1, { 1, 3 }))
assert(partial.kind == "montecarlo" and partial.done == 31 - 10, "two of three shards: " ..
       tostring(partial))
refused({ "uq.merge", "files: expected the shards' study files, got none" }, uq.merge, {})
assert(not shell(string.format("%q --shard 1/2 -e 'uq.sobol(function(x) return x end, "
                               .. "{ uq.normal(0, 1) })'", mavuq)), "s:sobol in a shard")
assert(check.read(dir .. "/stderr"):find("uq.sobol: not in a shard (this is shard 1/2)", 1, true),
       check.read(dir .. "/stderr"))
assert(not shell(string.format("%q --shard 3/2 study.lua", mavuq)), "a shard beyond the count")
assert(check.read(dir .. "/stderr"):find("--shard: expected i/n with 1 <= i <= n, got '3/2'", 1,
                                         true), check.read(dir .. "/stderr"))

os.execute("rm -rf " .. dir)
print("shards: 3 ensembles in 3 shards merged, every query identical; all checks passed")
