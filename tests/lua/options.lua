-- options.lua - the binding's tables of options, read by a schema: for each
-- function that takes one, help(f) lists its options (read from a child
-- mavuq's output), and the function itself agrees with that list: every
-- option help names is one it takes (a value no option accepts, a
-- coroutine, is refused naming that option, what it expects and "got
-- thread"), a key help does not name is refused with the very list help
-- gives, and a typo of an option's name gets it offered. So too the options
-- of each entry of a definition's params, which help lists under it.
local check = require "check"
local refused = check.refused

local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir -p " .. dir))
local csv = dir .. "/data.csv"
local f = assert(io.open(csv, "w"))
f:write("a,b\n1,2\n3,5\n4,4\n")
f:close()

-- what the cases work on, made the same way here and in the child
local setup = [[
local pair = function(a) return { a, a * a } end
local mc = uq.montecarlo(pair, { uq.normal(0, 1, "a") }, { samples = 20 })
local p = uq.pce(pair, { uq.normal(0, 1, "a") }, { order = 2, samples = 12 })
local run = uq.simulate { plant = uq.plant.quadrotor {}, controller = uq.controller.mpc {},
                          waypoints = { { 0, 0, 0 }, { 0, 0, 0.2 } }, speed = 1, duration = 0.2 }
]]
local mc, p, run = load(setup .. "return mc, p, run", "setup", "t",
                        setmetatable({}, { __index = _G }))()

-- each function: its name in messages, how help reaches it, a call with the
-- options table o (the required options come from base)
local cases = {
  { "uq.plot.tunnel", "uq.plot.tunnel", uq.plot.tunnel, base = { result = mc, output = "y" } },
  { "uq.plot.moments", "uq.plot.moments", uq.plot.moments,
    base = { result = mc, outputs = { "y" } } },
  { "uq.plot.sobol", "uq.plot.sobol", uq.plot.sobol, base = { result = p, output = "y" } },
  { "uq.plot.histogram", "uq.plot.histogram", uq.plot.histogram,
    base = { result = mc, output = "y", t = 1 } },
  { "uq.plot.pdf", "uq.plot.pdf", uq.plot.pdf, base = { result = mc, output = "y", t = 1 } },
  { "uq.calibrate", "uq.calibrate", uq.calibrate,
    base = { model = function(q) return q.x end, parameters = { x = { 0, 1 } }, targets = 0 } },
  { "uq.distribution", "uq.distribution", uq.distribution,
    base = { quantile = function(u) return u end } },
  { "uq.empirical", "uq.empirical", uq.empirical, base = { file = csv, column = "a" } },
  { "mean", "p.mean", function(o) return p:mean("y", 1, o) end },
  { "var", "p.var", function(o) return p:var("y", 1, o) end },
  { "std", "p.std", function(o) return p:std("y", 1, o) end },
  { "sobol", "p.sobol", function(o) return p:sobol("y", 1, o) end },
  { "quantile", "p.quantile", function(o) return p:quantile("y", 0.5, 1, o) end },
  { "probability", "p.probability", function(o) return p:probability("y", "<", 0, 1, o) end },
  { "pdf", "mc.pdf", function(o) return mc:pdf("y", 1, o) end },
  { "eval", "p.eval", function(o) return p:eval({ 0 }, o) end },
  { "save", "p.save", function(o) return p:save(dir .. "/never.h5", o) end },
  { "write_csv", "p.write_csv", function(o) return p:write_csv(dir .. "/never.csv", nil, o) end },
  { "run:write_csv", "run.write_csv",
    function(o) return run:write_csv(dir .. "/never.csv", nil, o) end },
  { "uq.disturbance.define", "uq.disturbance.define", uq.disturbance.define,
    base = { name = "never_d", force = print } },
  { "uq.controller.define", "uq.controller.define", uq.controller.define,
    base = { name = "never_c", update = print } },
}
-- the entries of a definition's params: a call with the entry e
for _, define in ipairs { "uq.disturbance.define", "uq.controller.define" } do
  local c
  for _, k in ipairs(cases) do if k[1] == define then c = k end end
  cases[#cases + 1] = { define .. ": params[1]", define .. ".params", function(e)
    local o = {}
    for k, v in pairs(c.base) do o[k] = v end
    o.params = { e }
    return c[3](o)
  end, base = { name = "k", default = 1 } }
end

-- help of every function in one child mavuq, each after a line "== <how
-- help reaches it>"; an entry's options are listed in its definition's
local script = dir .. "/help.lua"
f = assert(io.open(script, "w"))
f:write(setup)
for _, c in ipairs(cases) do
  if not c[2]:find("%.params$") then
    f:write(string.format("print(%q) help(%s)\n", "== " .. c[2], c[2]))
  end
end
f:close()
local child = assert(io.popen(string.format("%q %q 2>&1", arg[-1], script)))
local helped, current, listing, entries = {}, nil, false, nil
for line in child:lines() do
  local name = line:match("^== (.*)$")
  local of = line:match("^    each entry of (%S+):$")
  if name then
    current, listing, entries = name, false, nil
    helped[name] = {}
  elseif line == "options:" then
    listing = true
  elseif of then
    entries = {}
    helped[current .. "." .. of] = entries
  elseif current and listing then
    local option, entry = line:match("^  (%S+)"), line:match("^      (%S+)")
    if option then table.insert(helped[current], option) end
    if entry then table.insert(entries, entry) end
  end
end
assert(child:close(), "the child mavuq failed")

local function with(base, key, value)
  local o = {}
  for k, v in pairs(base or {}) do o[k] = v end
  o[key] = value
  return o
end

local thread, checked = coroutine.create(print), 0
for _, c in ipairs(cases) do
  local fn, call, names = c[1], c[3], helped[c[2]]
  assert(names and #names > 0, fn .. ": help lists no options")
  -- every option help lists is taken, and named when its value is of no kind
  for _, name in ipairs(names) do
    refused({ fn .. ": option '" .. name .. "': expected ", ", got thread" }, call,
            with(c.base, name, thread))
    checked = checked + 1
  end
  -- a key help does not list is refused with help's list
  local list = table.concat(names, ", ")
  refused({ fn .. ": no option 'unlisted' (options: " .. list .. ")" }, call,
          with(c.base, "unlisted", 1))
  -- a typo of the longest name (its last letter dropped) is offered it
  local longest = names[1]
  for _, name in ipairs(names) do
    if #name > #longest then longest = name end
  end
  refused({ fn .. ": no option '" .. longest:sub(1, -2) .. "' (did you mean '" .. longest ..
            "'?) (options: " .. list .. ")" }, call, with(c.base, longest:sub(1, -2), 1))
end

-- the kinds' messages: a range, an integer, a choice with its nearest, an
-- array's length and elements, a required option
refused({ "pdf: option 'points': expected an integer in [2, 100000], got 1" },
        mc.pdf, mc, "y", 1, { points = 1 })
refused({ "pdf: option 'points': expected an integer in [2, 100000], got 2.5" },
        mc.pdf, mc, "y", 1, { points = 2.5 })
refused({ "pdf: option 'bandwidth': expected a number > 0, got 0" },
        mc.pdf, mc, "y", 1, { bandwidth = 0 })
refused({ "pdf: option 'bandwidth': expected a number > 0, got nan" },
        mc.pdf, mc, "y", 1, { bandwidth = 0 / 0 })
refused({ "pdf: option 'at[2]': expected a number, got string" },
        mc.pdf, mc, "y", 1, { at = { 0, "x" } })
refused({ "pdf: option 'at': expected an array of 1 to 100000 numbers, got an empty table" },
        mc.pdf, mc, "y", 1, { at = {} })
refused({ "quantile: option 'ci': expected a number in (0, 1), got 1" },
        p.quantile, p, "y", 0.5, 1, { ci = 1 })
refused({ "uq.plot.sobol: option 'index': expected one of 'first', 'total', got 'totl' " ..
          "(did you mean 'total'?)" }, uq.plot.sobol, { result = p, output = "y", index = "totl" })
refused({ "uq.plot.tunnel: option 'quantiles': expected an array of 1 to 8 numbers in (0, 1), " ..
          "got 9 values" }, uq.plot.tunnel,
        { result = mc, output = "y", quantiles = { 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9 } })
refused({ "uq.distribution: option 'quantile': expected a function, got nil" },
        uq.distribution, { points = 10 })
refused({ "write_csv: options: expected a table, got number" },
        p.write_csv, p, dir .. "/never.csv", nil, 1)
refused({ "uq.calibrate: option 'targets': expected a number or a table, got nil" },
        uq.calibrate, { model = function(q) return q.x end, parameters = { x = { 0, 1 } } })

-- the defaults help shows are those the functions use
assert(#mc:pdf("y", 1).x == 200, "pdf: points default to 200")
assert(#mc:pdf("y", 1, { points = 7 }).x == 7, "pdf: points given")
local d = uq.distribution { quantile = function(u) return u end, name = "u" }
assert(d.name == "u", "uq.distribution: the name option")
assert(uq.empirical { file = csv, column = "b" }.mean == (2 + 5 + 4) / 3,
       "uq.empirical: the column option")
assert(not io.open(dir .. "/never.h5") and not io.open(dir .. "/never.csv"),
       "a refused call wrote a file")
for _, c in ipairs(uq.components()) do
  assert(c.name ~= "never_d" and c.name ~= "never_c", "a refused definition was registered")
end
os.execute("rm -rf " .. dir)
print(string.format("options: %d functions, %d options checked against their help", #cases,
                    checked))
