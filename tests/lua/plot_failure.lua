-- plot_failure.lua - run with a gnuplot that fails (fixtures/fake_gnuplot
-- first on PATH): the error summarises what it said (where and why, not
-- the script lines it echoes), its warnings go to stderr, and the plot and
-- data files there before are as they were, with nothing left over.
local check = require "check"
local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir " .. dir))
local r = uq.montecarlo(function(a) return { a, 2 * a } end, { uq.normal(0, 1) }, { samples = 8 })
local file, csv = dir .. "/kept.svg", dir .. "/kept.plot.csv"
for _, path in ipairs { file, csv } do
  local out = assert(io.open(path, "w"))
  out:write("the user's own\n")
  out:close()
end
check.refused({ "uq.plot.tunnel: gnuplot failed (exit status 1): line 9: no valid points" },
              uq.plot.tunnel, { result = r, output = "y", file = file })
local ok, msg = pcall(uq.plot.tunnel, { result = r, output = "y", file = file })
assert(not msg:find("plot '", 1, true) and not msg:find("^", 1, true), msg)
for _, path in ipairs { file, csv } do
  assert(io.open(path):read("a") == "the user's own\n", path .. " changed")
end
local listing = io.popen("ls " .. dir):read("a")
assert(listing == "kept.plot.csv\nkept.svg\n", "left over: " .. listing)
os.execute("rm -r " .. dir)
print("plot_failure: all checks passed")
