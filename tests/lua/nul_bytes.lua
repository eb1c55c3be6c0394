-- nul_bytes.lua - a string with an embedded NUL byte would be cut short
-- in C ("mass\0x" setting mass, "a\0b.csv" writing a): every name, key,
-- path, choice and preset the API hands to C refuses one, naming the
-- function and the field.
local check = require "check"
local Q = uq.plant.quadrotor
local s = uq.scenario { plant = Q {}, controller = uq.controller.pid {},
  disturbance = uq.disturbance.sine_gust { amplitude = { uq.normal(0.2, 0.05, "ax"), 0, 0 } },
  waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1, duration = 1 }
local run = s:run()
local mc = s:montecarlo { samples = 4, outputs = { "rx" } }
local q = Q {}
local gust = function() return 0, 0, 0 end
local cases = {
  { { "quadrotor", "parameter name", "NUL" }, Q, { ["mass\0x"] = 1 } },
  { { "quadrotor", "parameter name", "NUL" }, function() q["mass\0x"] = 1 end },
  { { "quadrotor", "parameter name", "NUL" }, function() return q["mass\0x"] end },
  { { "quadrotor", "preset", "NUL" }, Q, { preset = "ardrone2\0x" } },
  { { "dryden", "realisation", "NUL" }, uq.disturbance.dryden, { realisation = "noise\0x" } },
  { { "uq.normal", "name", "NUL" }, uq.normal, 0, 1, "a\0b" },
  { { "uq.uniform", "name", "NUL" }, uq.uniform, 0, 1, "a\0b" },
  { { "run:write_csv", "path", "NUL" }, run.write_csv, run, "a\0b.csv" },
  { { "run:write_csv", "columns", "NUL" }, run.write_csv, run, "a.csv", { "rx\0y" } },
  { { "run:series", "name", "NUL" }, run.series, run, "rx\0y" },
  { { "write_csv", "path", "NUL" }, mc.write_csv, mc, "a\0b.csv" },
  { { "write_csv", "names", "NUL" }, mc.write_csv, mc, "a.csv", { "rx\0y" } },
  { { "write_samples", "path", "NUL" }, mc.write_samples, mc, "a\0b.csv" },
  { { "mean", "name", "NUL" }, mc.mean, mc, "rx\0y", 0.5 },
  { { "result", "field", "NUL" }, function() return mc["kind\0x"] end },
  { { "run", "field", "NUL" }, function() return run["status\0x"] end },
  { { "scenario", "field", "NUL" }, function() return s["plant\0x"] end },
  { { "uq.load_plugin", "path", "NUL" }, uq.load_plugin, "./a\0b.so" },
  { { "uq.plant", "name", "NUL" }, function() return uq.plant["quadrotor\0x"] end },
  { { "uq.disturbance.define", "name", "NUL" }, uq.disturbance.define,
    { name = "push\0x", force = gust } },
  { { "uq.disturbance.define", "doc", "NUL" }, uq.disturbance.define,
    { name = "push", doc = "a\0b", force = gust } },
  { { "scenario:surrogate", "method", "NUL" }, s.surrogate, s, { method = "lars\0x" } },
  { { "scenario:pce", "option name", "NUL" }, s.pce, s, { ["order\0x"] = 2 } },
  { { "scenario:pce", "design", "NUL" }, s.pce, s, { design = "lhs\0x" } },
  { { "scenario:montecarlo", "outputs", "NUL" }, s.montecarlo, s,
    { samples = 2, outputs = { "rx\0y" } } },
  { { "uq.plot.tunnel", "file", "NUL" }, uq.plot.tunnel,
    { result = mc, output = "rx", file = "a\0b.svg" } },
  { { "uq.plot.tunnel", "output", "NUL" }, uq.plot.tunnel, { result = mc, output = "rx\0y" } },
}
for _, c in ipairs(cases) do
  check.refused(c[1], table.unpack(c, 2))
end
-- the messages show what was given up to the NUL, and where it is
check.refused({ "\"mass\\0...\"", "(6 bytes, a NUL at byte 5)" }, Q, { ["mass\0x"] = 1 })
print(string.format("nul_bytes: %d cases refused", #cases))
