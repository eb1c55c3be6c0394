-- shards.lua - ensembles split into shards for job arrays: a script run as
-- `mavuq --shard i/3` for i = 1, 2, 3 (three processes) saves each of its
-- ensembles' shards, and uq.merge (or `mavuq --merge`) makes of them the
-- result one process makes, every query identical bit for bit, for the
-- ensembles of fixtures/split_study.lua (PCE fits made at the merge, failed
-- samples, a Lua function). Merging shards of other ensembles, or of another
-- split, is refused; a missing shard leaves pending samples and no fit;
-- s:sobol and store = "moments" are refused in a shard, as is a bad
-- --shard. A shard's result says it is partial (shard i of n), its queries
-- that their numbers are the shard's, and uq.shard() says which shard.
local check = require "check"
local same, queries, refused = check.same, check.queries, check.refused
uq.quiet(true)
local mavuq = assert(arg[-1], "the program's path")
local fixtures = assert(arg[0]:match("^(.*)/[^/]*$"), "the test's directory") .. "/fixtures"
local dir = check.tempdir()
assert(os.execute(string.format("cp %q/split_study.lua %q", fixtures, dir)))

local function shell(command)
  return os.execute("cd " .. dir .. " && " .. command .. " 2>" .. dir .. "/stderr")
end
for i = 1, 3 do
  assert(shell(string.format("%q --shard %d/3 split_study.lua >/dev/null", mavuq, i)),
         "shard " .. i)
end
local err = check.read(dir .. "/stderr")
assert(err:find("uq.montecarlo: shard 3/3: samples 34..50 of 50 saved to shard3of3.4.h5", 1, true),
       "the shard says what it saved: " .. err)

local one = check.run_split_study(fixtures) -- the same ensembles in this one process
local function shards(k, list)
  local files = {}
  for _, i in ipairs(list or { 1, 2, 3 }) do
    files[#files + 1] = string.format("%s/shard%dof3.%d.h5", dir, i, k)
  end
  return files
end
local merged = { uq.merge(shards(1)), uq.merge(shards(2)), uq.merge(shards(3, { 3, 1, 2 })),
                 uq.merge(shards(4)) }
assert(merged[1].kind == "pce" and #merged[3]:failures() > 0, "a fit and failures")
for k, r in ipairs(one) do
  same(queries(r, dir .. "/one" .. k), queries(merged[k], dir .. "/merged" .. k),
       "ensemble " .. k)
end

-- A shard knows it is one (uq.shard(): i and n, nil outside), and its
-- result says it is partial: print names the shard and counts the other
-- shards' samples as theirs (the split of mavuq(1): shard i of n runs
-- samples floor(N (i - 1) / n) + 1 .. floor(N i / n)), its status is
-- completed, r.warning and the first query's note on stderr say its
-- numbers are its samples' alone; and they are: its mean is that of the
-- one-process result's samples of that range. So is the shard's file
-- once loaded, and a refit of the shard's result.
assert(uq.shard() == nil, "outside a shard: nil")
local part = [[
uq.quiet(true)
print(uq.shard())
local r = uq.montecarlo(function(x) return x * x end, { uq.uniform(0, 1, "x") },
                        { samples = 50, seed = 5 })
print(r)
print(r.status, r:mean("y"))
print(r:std("y"))
print(r.warning)
print(r:refit { order = 2 })
]]
assert(os.execute("mkdir " .. dir .. "/part")) -- its shard files apart from the others'
local f = assert(io.open(dir .. "/part/part.lua", "w"))
f:write(part)
f:close()
assert(shell(string.format("cd part && %q --shard 2/3 part.lua >%s/out", mavuq, dir)),
       "shard 2/3")
local lo, hi = 50 * (2 - 1) // 3 + 1, 50 * 2 // 3 -- 17 .. 33: 17 samples
local out, err = check.read(dir .. "/out"), check.read(dir .. "/stderr")
local lines = {}
for l in out:gmatch("[^\n]+") do lines[#lines + 1] = l end
assert(lines[1] == "2\t3", "uq.shard() in shard 2/3: " .. lines[1])
local marked = string.format("%d done, 0 failed, %d in other shards; shard 2 of 3 (partial)",
                             hi - lo + 1, 50 - (hi - lo + 1))
assert(lines[2]:find(marked, 1, true), "the shard's print: " .. lines[2])
assert(not out:find("not run", 1, true), "no sample of this shard is not run: " .. out)
local caution = string.format("shard 2 of 3 (partial): the numbers are of its %d done samples "
                              .. "alone, not of the ensemble's 50", hi - lo + 1)
assert(err:find("mean: " .. caution, 1, true), "the query's note: " .. err)
local _, notes = err:gsub("shard 2 of 3 %(partial%)", "")
assert(notes == 1, "one note for the result's queries: " .. err)
assert(lines[5]:find(caution, 1, true), "r.warning: " .. lines[5])
assert(lines[6]:find(marked, 1, true), "a refit of the shard: " .. lines[6])
local status, mean = lines[3]:match("^(%a+)\t(%S+)\t")
assert(status == "completed", "the shard's status: " .. lines[3])
local whole = uq.montecarlo(function(x) return x * x end, { uq.uniform(0, 1, "x") },
                            { samples = 50, seed = 5 })
local ys, sum = whole:sample("y"), 0
for i = lo, hi do sum = sum + ys[i] end
check.near(tonumber(mean), sum / (hi - lo + 1), 1e-12, "the shard's mean, of its samples")
local loaded = uq.load(dir .. "/part/shard2of3.1.h5")
assert(tostring(loaded):find(marked, 1, true), "the loaded shard: " .. tostring(loaded))

-- mavuq --merge writes the merged study
assert(shell(string.format("%q --merge whole.h5 %s >/dev/null", mavuq,
                           table.concat(shards(1), " "))), "mavuq --merge")
same(queries(one[1], dir .. "/one"), queries(uq.load(dir .. "/whole.h5"), dir .. "/cli"),
     "--merge")

-- what is refused
refused({ "uq.merge", "a shard of another ensemble (it asks for another fit)" }, uq.merge,
        { shards(1)[1], shards(3)[2] })
refused({ "uq.merge", "not of one design" }, uq.merge, { shards(3)[1], shards(4)[2] })
local partial = uq.merge(shards(1, { 1, 3 }))
assert(partial.kind == "montecarlo" and partial.done == 31 - 10, "two of three shards: " ..
       tostring(partial))
refused({ "uq.merge", "files: expected the shards' study files, got none" }, uq.merge, {})

-- shards of ensembles that differ only in what runs (the same inputs,
-- seed and counts) are refused at the merge, naming the difference: another
-- controller, and a disturbance written in Lua with other code
local function shard_of(i, body)
  local script = string.format("%s/other%d.lua", dir, i)
  local w = assert(io.open(script, "w"))
  w:write("uq.quiet(true)\n", body)
  w:close()
  assert(shell(string.format("%q --shard %d/2 other%d.lua >/dev/null", mavuq, i, i)),
         check.read(dir .. "/stderr"))
  local path = string.format("%s/shard%dof2.1.h5", dir, i)
  local kept = string.format("%s/other%d.h5", dir, i)
  assert(os.rename(path, kept))
  return kept
end
local scenario_with = [[
local gust = uq.disturbance.define { name = "gust", params = { { name = "a", default = 0 } },
  force = function(t, state, p) return %s, 0, 0 end }
local s = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.%s {},
  disturbance = gust { a = uq.normal(0.1, 0.02) }, waypoints = { { 0, 0, 0 }, { 0.2, 0, 0 } },
  speed = 1, duration = 1 }
s:montecarlo { samples = 8, seed = 3, outputs = { "rx" } }
]]
local pid1 = shard_of(1, scenario_with:format("p.a", "pid"))
local mpc2 = shard_of(2, scenario_with:format("p.a", "mpc"))
refused({ "uq.merge", "made by another ensemble", "controller pid", "controller mpc" }, uq.merge,
        { pid1, mpc2 })
local code2 = shard_of(2, scenario_with:format("2 * p.a", "pid"))
refused({ "uq.merge", "made by another ensemble", "lua model gust: force bytecode" }, uq.merge,
        { pid1, code2 })
local pid2 = shard_of(2, scenario_with:format("p.a", "pid"))
assert(uq.merge { pid1, pid2 }.done == 8, "the shards of one ensemble merge")

-- mavuq --merge never writes over one of its inputs
local before = check.read(pid1)
assert(not shell(string.format("%q --merge %q %q %q", mavuq, pid1, pid1, pid2)), "over an input")
assert(check.read(dir .. "/stderr"):find("the merge would write over one of its inputs", 1, true),
       check.read(dir .. "/stderr"))
assert(check.read(pid1) == before, "the input is as it was")
assert(not shell(string.format("%q --shard 1/2 -e 'uq.sobol(function(x) return x end, "
                               .. "{ uq.normal(0, 1) })'", mavuq)), "s:sobol in a shard")
assert(check.read(dir .. "/stderr"):find("uq.sobol: not in a shard (this is shard 1/2)", 1, true),
       check.read(dir .. "/stderr"))
assert(not shell(string.format("%q --shard 1/2 -e 'uq.montecarlo(function(x) return x end, "
                               .. "{ uq.normal(0, 1) }, { store = \"moments\" })'", mavuq)),
       "store = moments in a shard")
assert(check.read(dir .. "/stderr"):find('uq.montecarlo: store: "moments" runs in one process or '
                                         .. "under MPI: expected no --shard", 1, true),
       check.read(dir .. "/stderr"))
assert(not shell(string.format("%q --shard 3/2 split_study.lua", mavuq)),
       "a shard beyond the count")
assert(check.read(dir .. "/stderr"):find("--shard: expected i/n with 1 <= i <= n, got '3/2'", 1,
                                         true), check.read(dir .. "/stderr"))

os.execute("rm -rf " .. dir)
print("shards: 4 ensembles in 3 shards merged, every query identical; all checks passed")
