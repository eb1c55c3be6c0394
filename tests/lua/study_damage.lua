-- study_damage.lua - fault injection on study files: 300 copies of a saved
-- study, each with one bit flipped at a random place, and 40 truncated at
-- random lengths. Every load either is refused with a message naming
-- uq.load, or gives back a result whose every query is the saved one's:
-- damage is never read as other numbers. (Under the sanitizers this test
-- runs with HDF5's own allocations left out of the leak check: HDF5 1.10
-- keeps memory on the error paths of damaged files.)
local check = require "check"
uq.quiet(true)
local dir = check.tempdir()
local r = check.flaky_scenario():montecarlo { samples = 20, seed = 2, outputs = { "rx" } }
local path = dir .. "/study.h5"
r:save(path)
local bytes = check.read(path)
local want = check.queries(r, dir .. "/want")
math.randomseed(7)
local refused, same = 0, 0
local function try(damaged, what)
  local f = assert(io.open(dir .. "/damaged.h5", "wb"))
  f:write(damaged)
  f:close()
  local ok, loaded = pcall(uq.load, dir .. "/damaged.h5")
  if not ok then
    assert(loaded:find("uq.load: ", 1, true), what .. ": " .. loaded)
    refused = refused + 1
  else
    check.same(want, check.queries(loaded, dir .. "/got"), what .. " read as other numbers")
    same = same + 1
  end
end
for k = 1, 300 do
  local at = math.random(#bytes)
  local bit = 1 << math.random(0, 7)
  try(bytes:sub(1, at - 1) .. string.char(bytes:byte(at) ~ bit) .. bytes:sub(at + 1),
      string.format("bit %d of byte %d", bit, at))
end
for k = 1, 40 do
  local len = math.random(0, #bytes - 1)
  try(bytes:sub(1, len), "cut at " .. len)
end
os.execute("rm -rf " .. dir)
print(string.format("study_damage: %d damaged files refused, %d read as saved (the damage was "
                    .. "in unused bytes); none read as other numbers", refused, same))
