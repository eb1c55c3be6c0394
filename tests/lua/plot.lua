-- uq.plot: every kind of plot to SVG, PNG and the terminal through gnuplot,
-- the CSV each keeps (header, one line per output time, the numbers of the
-- result), and the errors: bad fields, gnuplot missing or failing.

local check = require "check"
local refused = check.refused

uq.quiet(true)
local s = check.gust_scenario(1)
local p = s:pce { order = 2, samples = 20, outputs = { "rx", "ry" } }
local mc = s:montecarlo { samples = 40, outputs = { "rx", "ry" } }
local times = p:times()
local nt = #times

-- a fresh directory for the files
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir " .. dir))
local made = {}
local function path(name)
  made[#made + 1] = dir .. "/" .. name
  return made[#made]
end

local read = check.read

local function csv_lines(file)
  local lines = {}
  for line in io.lines(file) do lines[#lines + 1] = line end
  return lines
end

-- the values of line i of a CSV
local function fields(line)
  local v = {}
  for x in line:gmatch("[^,]+") do v[#v + 1] = tonumber(x) end
  return v
end

local function near_rel(got, want, what)
  check.near(got, want, 1e-9 * math.abs(want) + 1e-15, what)
end

-- the plot file is there: an SVG with these texts, or a PNG
local function drawn(file, texts)
  local data = read(file)
  assert(#data > 0, file .. " is empty")
  if file:match("%.png$") then
    assert(data:sub(1, 8) == "\137PNG\r\n\26\n", file .. ": not a PNG")
    return
  end
  assert(data:find("<svg", 1, true), file .. ": not an SVG")
  for _, t in ipairs(texts) do
    assert(data:find(t, 1, true), string.format("%s lacks %q", file, t))
  end
end

-- tunnel: PCE with Monte Carlo on top; SVG and PNG
for _, ext in ipairs { "svg", "png" } do
  local file = path("tunnel." .. ext)
  local f, c = uq.plot.tunnel { result = p, output = "rx", sigmas = { 1, 3 }, compare = mc,
                                file = file }
  assert(f == file and c == dir .. "/tunnel.plot.csv", "tunnel returns the plot and its CSV")
  drawn(file, { "t [s]", "r_x [m]", "pce_regression mean", "pce_regression ±1σ",
                 "pce_regression ±3σ", "Monte Carlo mean", "Monte Carlo ±3σ" })
end
made[#made + 1] = dir .. "/tunnel.plot.csv"
local lines = csv_lines(dir .. "/tunnel.plot.csv")
assert(lines[1] == "t,rx_mean,rx_std,compare_mean,compare_std", lines[1])
assert(#lines == nt + 1, "tunnel CSV: one line per output time")
local pstd, mstd = p:std("rx"), mc:std("rx")
for _, k in ipairs { 1, 2, nt // 2, nt } do
  local v = fields(lines[k + 1])
  near_rel(v[1], times[k], "t")
  near_rel(v[2], p:mean("rx")[k], "rx_mean")
  near_rel(v[3], pstd[k], "rx_std at k = " .. k)
  near_rel(v[5], mstd[k], "compare_std at k = " .. k)
end

-- a Monte Carlo tunnel alone, its CSV where asked
local f, c = uq.plot.tunnel { result = mc, output = "ry", sigmas = { 2 }, file = path("mc.svg"),
                              csv = path("mc_data.csv"), title = "my 'title'" }
assert(f == dir .. "/mc.svg" and c == dir .. "/mc_data.csv")
drawn(f, { "r_y [m]", "Monte Carlo ±2σ", "Monte Carlo mean", "my 'title'" })
lines = csv_lines(c)
assert(lines[1] == "t,ry_mean,ry_std" and #lines == nt + 1, lines[1])
near_rel(fields(lines[nt + 1])[3], mc:std("ry", times[nt]), "MC ry_std")

-- moments of several outputs
for _, ext in ipairs { "svg", "png" } do
  local file = path("moments." .. ext)
  uq.plot.moments { result = p, outputs = { "rx", "ry" }, file = file }
  drawn(file, { "t [s]", "mean [m]", "std [m]", "r_x", "r_y" })
end
made[#made + 1] = dir .. "/moments.plot.csv"
lines = csv_lines(dir .. "/moments.plot.csv")
assert(lines[1] == "t,rx_mean,rx_std,ry_mean,ry_std" and #lines == nt + 1, lines[1])
for _, k in ipairs { 2, nt } do
  local v = fields(lines[k + 1])
  near_rel(v[3], pstd[k], "moments rx_std")
  near_rel(v[5], p:std("ry")[k], "moments ry_std")
end

-- Sobol indices, first-order and total
for _, index in ipairs { "first", "total" } do
  for _, ext in ipairs { "svg", "png" } do
    local file = path("sobol_" .. index .. "." .. ext)
    uq.plot.sobol { result = p, output = "rx", index = index, file = file }
    drawn(file, { "t [s]", "Sobol index", "xi1", "xi4", index == "total" and "total" or "first" })
  end
  made[#made + 1] = dir .. "/sobol_" .. index .. ".plot.csv"
  lines = csv_lines(dir .. "/sobol_" .. index .. ".plot.csv")
  assert(lines[1] == "t,xi1,xi4" and #lines == nt + 1, lines[1])
  local k = nt // 2
  local S = p:sobol("rx", times[k])[index]
  local v = fields(lines[k + 1])
  near_rel(v[2], S.xi1, index .. " S(xi1)")
  near_rel(v[3], S.xi4, index .. " S(xi4)")
end

-- histograms: of a metric from the surrogate, of a series at t from the samples
for _, ext in ipairs { "svg", "png" } do
  local file = path("hist." .. ext)
  uq.plot.histogram { result = p, output = "rmse_x", file = file }
  drawn(file, { "rmse_x [m]", "density [1/m]", "pce_regression surrogate draws", "20000" })
  file = path("hist_mc." .. ext)
  uq.plot.histogram { result = mc, output = "rx", t = 3, bins = 10, file = file }
  drawn(file, { "r_x [m]", "Monte Carlo samples", "t = 3 s" })
end
for name, bins in pairs { hist = 30, hist_mc = 10 } do
  made[#made + 1] = dir .. "/" .. name .. ".plot.csv"
  lines = csv_lines(dir .. "/" .. name .. ".plot.csv")
  assert(lines[1] == "bin_center,density" and #lines == bins + 1, name .. ": " .. lines[1])
  local area = 0
  for i = 2, #lines do
    local v = fields(lines[i])
    local w = i > 2 and v[1] - fields(lines[i - 1])[1] or fields(lines[3])[1] - v[1]
    area = area + v[2] * w
  end
  check.near(area, 1, 1e-9, name .. ": a density")
end

-- the terminal: drawn on standard output; no CSV unless asked
f, c = uq.plot.tunnel { result = p, output = "rx", compare = mc }
assert(f == nil and c == nil, "the terminal plot keeps no file")
f, c = uq.plot.sobol { result = p, output = "rx", csv = path("term.csv") }
assert(f == nil and c == dir .. "/term.csv" and #csv_lines(c) == nt + 1)

-- the errors
local r = { result = p, output = "rx" }
local function with(t)
  local o = {}
  for k, v in pairs(r) do o[k] = v end
  for k, v in pairs(t) do o[k] = v end
  return o
end
local T = uq.plot.tunnel
refused({ "uq.plot.tunnel: option 'result': expected a result, got nil" }, T,
        { output = "rx" })
refused({ "uq.plot.tunnel: option 'result': expected a result, got table" }, T,
        with { result = {} })
refused({ "uq.plot.tunnel: output: no output 'rxx' (did you mean 'rx'?)" }, T,
        with { output = "rxx" })
refused({ "uq.plot.tunnel: option 'output': expected a string, got nil" }, T, { result = p })
refused({ "uq.plot.tunnel: output: expected a series over time, got the scalar 'rmse_x'" }, T,
        with { output = "rmse_x" })
refused({ "uq.plot.tunnel: file: expected a name ending in .svg or .png, got 'x.pdf'" }, T,
        with { file = "x.pdf" })
refused({ "uq.plot.tunnel: option 'file': expected a string, got number" }, T, with { file = 3 })
refused({ "uq.plot.tunnel: no option 'sigma' (did you mean 'sigmas'?) (options: result, " ..
          "output, sigmas," }, T,
        with { sigma = { 1 } })
refused({ "uq.plot.tunnel: option 'sigmas[2]': expected a number > 0, got -1" }, T,
        with { sigmas = { 1, -1 } })
refused({ "uq.plot.tunnel: option 'sigmas': expected an array of 1 to 8 numbers > 0, got number" },
        T,
        with { sigmas = 2 })
refused({ "uq.plot.tunnel: option 'compare': expected a result, got string" },
        T, with { compare = "mc" })
local fr = uq.montecarlo(function(a) return { a, a } end, { uq.normal(0, 1, "a") },
                         { samples = 5 })
refused({ "uq.plot.tunnel: compare: no output 'rx'" }, T, with { compare = fr })
local short = uq.scenario {
  plant = uq.plant.quadrotor {}, controller = uq.controller.mpc {},
  disturbance = uq.disturbance.sine_gust { amplitude = { 0.2 + 0.1 * uq.normal(0, 1, "xi1"), 0.2, 0.2 } },
  waypoints = { { 1, 1, 0 }, { 1, 1, 1 } }, speed = 1 }
refused({ "uq.plot.tunnel: compare: expected a result over the output times of result (" ..
          nt .. " from 0 to 5), got" }, T,
        with { compare = short:montecarlo { samples = 5, outputs = { "rx" } } })
refused({ "uq.plot.tunnel: expected a table of options", "got string" }, T, "rx")
refused({ "uq.plot.tunnel: file: cannot write '" .. dir .. "/no/x.svg'" }, T,
        with { file = dir .. "/no/x.svg" })
refused({ "uq.plot.tunnel: csv: cannot write '" .. dir .. "/no/x.csv'" }, T,
        with { csv = dir .. "/no/x.csv" })
-- the plot and its data are one file each: the same name for both is refused,
-- and a refused plot leaves the files there as they were
local kept = path("kept.svg")
local out = assert(io.open(kept, "w"))
out:write("the user's own\n")
out:close()
refused({ "uq.plot.tunnel: csv: expected a file other than the plot's", "kept.svg" }, T,
        with { file = kept, csv = kept })
refused({ "uq.plot.tunnel: csv: cannot write" }, T,
        with { file = kept, csv = dir .. "/no/x.csv" })
assert(io.open(kept):read("a") == "the user's own\n", "a refused plot changed the file")
os.remove(kept)
refused({ "uq.plot.moments: option 'outputs': expected a table, got nil" },
        uq.plot.moments, { result = p })
refused({ "uq.plot.moments: outputs[2]: no output 'rz'" }, uq.plot.moments,
        { result = p, outputs = { "rx", "rz" } })
refused({ "uq.plot.sobol: result: expected a PCE result", "got a Monte Carlo result" },
        uq.plot.sobol, { result = mc, output = "rx" })
refused({ "uq.plot.sobol: option 'index': expected one of 'first', 'total', got 'both'" },
        uq.plot.sobol,
        with { index = "both" })
local H = uq.plot.histogram
refused({ "uq.plot.histogram: t: 'rx' is a series: expected a time t, got nil" }, H, r)
refused({ "uq.plot.histogram: t: expected a time in [0, 5], got 9" }, H, with { t = 9 })
refused({ "uq.plot.histogram: option 'bins': expected an integer in [1, 10000], got 0" }, H,
        { result = p, output = "rmse_x", bins = 0 })
refused({ "uq.plot.histogram: no option 'bin' (did you mean 'bins'?)" }, H,
        { result = p, output = "rmse_x", bin = 3 })

-- gnuplot missing, failing, and the terminal's temporary CSV removed: in a
-- child mavuq with another PATH
local prog, i = arg[-1], -1
while arg[i - 1] do i = i - 1; prog = arg[i] end
local script = path("child.lua")
local out = assert(io.open(script, "w"))
out:write([[
uq.quiet(true)
local r = uq.montecarlo(function(a) return { a, 2 * a } end, { uq.normal(0, 1, "a") },
                        { samples = 20 })
local ok, msg = pcall(uq.plot.moments, { result = r, outputs = { "y" } })
print(ok and "drawn" or msg)
]])
out:close()
local function child(env)
  local o = path("child.out")
  os.execute(string.format("%s '%s' '%s' > '%s' 2>&1", env, prog, script, o))
  return read(o)
end
local text = child("PATH=/nonexistent")
assert(text:find("uq.plot: gnuplot not found on PATH (install it: apt-get install gnuplot-nox)",
                 1, true), text)
assert(os.execute("mkdir " .. dir .. "/bin " .. dir .. "/tmp"))
local fake = path("bin/gnuplot")
out = assert(io.open(fake, "w"))
out:write("#!/bin/sh\ncat > /dev/null\necho 'gnuplot: fails on purpose' >&2\nexit 3\n")
out:close()
assert(os.execute("chmod +x " .. fake))
text = child(string.format("TMPDIR='%s/tmp' PATH='%s/bin:/usr/bin:/bin'", dir, dir))
assert(text:find("uq.plot.moments: gnuplot failed (exit status 3)", 1, true), text)
text = child(string.format("TMPDIR='%s/tmp'", dir))
assert(text:find("drawn", 1, true) and text:find("index k", 1, true), text)
local ls = io.popen("ls -A '" .. dir .. "/tmp'")
assert(ls:read("a") == "", "the temporary CSV is removed")
ls:close()

-- atomic writes: over existing files, a plot and its CSV are replaced whole
-- and nothing is left beside them; when the CSV cannot be written (a full
-- device) the plot there before is as it was
assert(os.execute("mkdir " .. dir .. "/w"))
local old_plot, old_csv = path("w/kept.svg"), path("w/kept.plot.csv")
for _, f in ipairs { old_plot, old_csv } do
  out = assert(io.open(f, "w"))
  out:write("the user's own\n")
  out:close()
end
local f1, c1 = uq.plot.tunnel { result = mc, output = "rx", file = old_plot }
assert(f1 == old_plot and c1 == old_csv, "the plot and its CSV")
assert(read(old_plot):find("<svg", 1, true) and read(old_csv):find("^t,"), "replaced")
local function listing()
  local l = io.popen("ls -A '" .. dir .. "/w'")
  local names = l:read("a")
  l:close()
  return names
end
assert(listing() == "kept.plot.csv\nkept.svg\n", "left over: " .. listing())
local drawn = read(old_plot)
refused({ "uq.plot.tunnel: csv: error writing '/dev/full': No space left on device" },
        uq.plot.tunnel, { result = mc, output = "rx", file = old_plot, csv = "/dev/full" })
assert(read(old_plot) == drawn, "the plot changed though its CSV failed")
assert(listing() == "kept.plot.csv\nkept.svg\n", "left over: " .. listing())

for k = #made, 1, -1 do os.remove(made[k]) end
for _, d in ipairs { "/bin", "/tmp", "/w", "" } do assert(os.remove(dir .. d)) end
print("plot: every plot kind drawn and checked")
