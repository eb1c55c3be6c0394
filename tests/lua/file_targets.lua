-- file_targets.lua - where the files mavuq writes go, and what a write
-- that cannot finish leaves. In child mavuq processes (the process itself
-- is at stake, so each runs under timeout, and a regression fails rather
-- than hangs):
--   * under a file size limit (ulimit -f, 32 KiB) r:save, r:write_samples
--     and a plot's CSV fail with an error, the old files are byte for byte
--     as they were, no temporary file is left, and the child exits 0;
--   * r:save and r:write_samples to a full disk (a tmpfs of 256 KiB,
--     mounted when the test runs as root; skipped, saying why, where it
--     cannot be) the same;
--   * writing to a pipe no process reads (r:write_samples, a plot's CSV,
--     a plot file, r:save, a checkpoint) fails within a second, naming the
--     pipe; to a pipe a process reads, r:write_samples writes what a file
--     gets.
-- In this process: a plot's CSV that names the plot file (through "./" or
-- a link, existing or not) is refused and the plot file kept; a study saved
-- through a dangling link is created where the link points, the link stays
-- a link and uq.load reads it through it; input names with quotes and
-- commas come back from a samples CSV through Python's csv module.
local check = require "check"
local refused, read = check.refused, check.read
uq.quiet(true)
local dir = check.tempdir()
local prog, i = arg[-1], -1
while arg[i - 1] do i = i - 1; prog = arg[i] end
if prog:find("/") and not prog:find("^/") then prog = os.getenv("PWD") .. "/" .. prog end

local function write(path, text)
  local f = assert(io.open(path, "wb"))
  f:write(text)
  f:close()
end

local function shell(cmd)
  local ok, how, code = os.execute(cmd)
  return ok and how == "exit" and code == 0
end

-- The names in directory d, one a line.
local function listing(d)
  local l = io.popen("ls -A '" .. d .. "'")
  local names = l:read("a")
  l:close()
  return names
end

local function no_temp(d)
  assert(not listing(d):find(".tmp-", 1, true), "a temporary file left in " .. d .. ":\n" ..
         listing(d))
end

-- Run the Lua text in a child mavuq in dir, after the shell commands
-- prefix (ulimit, say), under a timeout; true when it exited 0, and what
-- it printed.
local function child(name, text, prefix)
  local script = dir .. "/" .. name .. ".lua"
  write(script, "uq.quiet(true)\n" .. text)
  local out = dir .. "/" .. name .. ".out"
  local ok = shell(string.format("cd '%s' && timeout 120 sh -c '%s exec \"$0\" \"$1\"' '%s' " ..
                                 "'%s' > '%s' 2>&1", dir, prefix or "", prog, script, out))
  local text_out = read(out)
  os.remove(script)
  os.remove(out)
  return ok, text_out
end

-- A child script's result r: 600 samples of a series over 50 times (a
-- study file and a samples CSV of hundreds of KiB), and p: 10 samples over
-- 2000 times (a plot CSV of over 100 KiB).
local results = [[
local r = uq.montecarlo(function(a, b)
  local y = {}
  for k = 1, 50 do y[k] = a * k + b end
  return y
end, { uq.normal(0, 1, "a"), uq.uniform(0, 1, "b") }, { samples = 600, seed = 1 })
local p = uq.montecarlo(function(a)
  local y = {}
  for k = 1, 2000 do y[k] = a * k end
  return y
end, { uq.normal(0, 1, "a") }, { samples = 10, seed = 1 })
local function try(what, f, ...)
  local ok, msg = pcall(f, ...)
  print(what .. ": " .. (ok and "written" or msg))
end
]]

-- A small study saved here: the old file of the failed saves.
local small = uq.montecarlo(function(a) return { a, 2 * a } end, { uq.normal(0, 1, "a") },
                            { samples = 5, seed = 3 })

-- ---- a file size limit ----------------------------------------------------
local old_h5, old_csv = dir .. "/old.h5", dir .. "/old.csv"
local old_svg, old_plot_csv = dir .. "/old.svg", dir .. "/old.plot.csv"
small:save(old_h5)
write(old_csv, "the user's own samples\n")
write(old_svg, "the user's own plot\n")
write(old_plot_csv, "the user's own plot data\n")
local before = {}
for _, f in ipairs { old_h5, old_csv, old_svg, old_plot_csv } do before[f] = read(f) end
local ok, said = child("limit", results .. [[
try("save", r.save, r, "old.h5")
try("write_samples", r.write_samples, r, "old.csv")
try("plot", uq.plot.tunnel, { result = p, output = "y", file = "old.svg" })
print("the end")
]], "ulimit -f 64;") -- 64 blocks of 512 bytes
assert(ok and said:find("the end", 1, true), "the child under ulimit -f did not exit 0:\n" ..
       said)
assert(("\n" .. said):find("\nsave: [^\n]*old%.h5"), said)
assert(said:find("write_samples: path: error writing 'old.csv': File too large (past the " ..
                 "limit on file sizes, ulimit -f); the file is as it was", 1, true), said)
assert(said:find("plot: uq.plot.tunnel: csv: error writing 'old.plot.csv': File too large",
                 1, true), said)
for f, text in pairs(before) do assert(read(f) == text, f .. " changed under ulimit -f") end
no_temp(dir)
assert(uq.load(old_h5):mean("y", 2) == small:mean("y", 2), "the old study reads as it was")

-- ---- a full disk ------------------------------------------------------------
local full = dir .. "/full"
assert(shell("mkdir '" .. full .. "'"))
local id = io.popen("id -u")
local root = id:read("l") == "0"
id:close()
local mounted = root and shell("mount -t tmpfs -o size=256k tmpfs '" .. full .. "' 2>/dev/null")
if not mounted then
  print("file_targets: full disk skipped: " .. (root and "mount -t tmpfs was refused here"
        or "not root, so no file system of 256 KiB can be mounted"))
else
  local done, err = pcall(function()
    small:save(full .. "/old.h5")
    write(full .. "/old.csv", "the user's own samples\n")
    local h5, csv = read(full .. "/old.h5"), read(full .. "/old.csv")
    local ok_full, said_full = child("full", results .. [[
try("save", r.save, r, "full/old.h5")
try("write_samples", r.write_samples, r, "full/old.csv")
print("the end")
]])
    assert(ok_full and said_full:find("the end", 1, true),
           "the child writing to a full disk did not exit 0 (a crash at exit?):\n" ..
           said_full)
    assert(("\n" .. said_full):find("\nsave: [^\n]*full/old%.h5"), said_full)
    assert(said_full:find("write_samples: path: error writing 'full/old.csv': No space left " ..
                          "on device; the file is as it was", 1, true), said_full)
    assert(read(full .. "/old.h5") == h5, "the old study changed on a full disk")
    assert(read(full .. "/old.csv") == csv, "the old CSV changed on a full disk")
    no_temp(full)
  end)
  shell("umount '" .. full .. "'")
  assert(done, err)
end
assert(shell("rmdir '" .. full .. "'"))

-- ---- pipes --------------------------------------------------------------------
assert(shell(string.format("cd '%s' && mkfifo pipe pipe.svg read_pipe", dir)))
local ok_pipe, said_pipe = child("pipes", results .. [[
local function now()
  local date = io.popen("date +%s.%N")
  local t = date:read("n")
  date:close()
  return t
end
local function timed(what, f, ...)
  local t0 = now()
  local ok, msg = pcall(f, ...)
  print(string.format("%s: %.3f s: %s", what, now() - t0, ok and "written" or msg))
end
timed("write_samples", r.write_samples, r, "pipe")
timed("plot csv", uq.plot.moments, { result = p, outputs = { "y" }, csv = "pipe" })
timed("plot file", uq.plot.moments, { result = p, outputs = { "y" }, file = "pipe.svg" })
timed("save", r.save, r, "pipe")
timed("checkpoint", uq.montecarlo, function(a) return a end, { uq.normal(0, 1) },
      { samples = 4, checkpoint = "pipe" })
-- a pipe that cat reads: the samples as a file gets them (tried until cat
-- has opened it)
r:write_samples("regular.csv")
os.execute("cat read_pipe > copy.csv &")
local written
for _ = 1, 100 do
  written = pcall(r.write_samples, r, "read_pipe")
  if written then break end
  os.execute("sleep 0.05")
end
print("through a read pipe: " .. tostring(written))
print("the end")
]])
assert(ok_pipe and said_pipe:find("the end", 1, true),
       "the child writing to pipes did not finish (blocked?):\n" .. said_pipe)
local function pipe_refused(what, ...)
  local line = said_pipe:match("\n?(" .. what:gsub("%p", "%%%0") .. ": [^\n]*)")
  assert(line, what .. " missing:\n" .. said_pipe)
  local seconds = tonumber(line:match(": ([%d.]+) s: "))
  assert(seconds and seconds < 1, what .. " took over a second: " .. line)
  for _, w in ipairs { ... } do assert(line:find(w, 1, true), line .. " lacks " .. w) end
end
local no_reader = "it is a pipe and no process reads it"
pipe_refused("write_samples", "path: cannot write 'pipe': " .. no_reader)
pipe_refused("plot csv", "uq.plot.moments: csv: cannot write 'pipe': " .. no_reader)
pipe_refused("plot file", "uq.plot.moments: file: cannot write 'pipe.svg': " .. no_reader)
pipe_refused("save", "path: cannot write 'pipe': " .. no_reader)
pipe_refused("checkpoint", "uq.montecarlo: checkpoint: expected a regular file for a study, " ..
             "got 'pipe', a pipe")
assert(said_pipe:find("through a read pipe: true", 1, true), said_pipe)
local copy, regular = dir .. "/copy.csv", dir .. "/regular.csv"
for _ = 1, 100 do -- cat ends when the writer closed the pipe
  if read(copy) == read(regular) then break end
  shell("sleep 0.05")
end
assert(#read(regular) > 100000 and read(copy) == read(regular),
       "the samples read from the pipe differ from the file's")
for _, f in ipairs { "pipe", "pipe.svg", "read_pipe", "copy.csv", "regular.csv" } do
  assert(os.remove(dir .. "/" .. f))
end
no_temp(dir)

-- ---- a plot's CSV is not its file under another name ----------------------
local plot = dir .. "/t.svg"
local function same_file_refused(csv, what)
  refused({ "uq.plot.moments: csv: expected a file other than the plot's", csv, plot },
          uq.plot.moments, { result = small, outputs = { "y" }, file = plot, csv = csv })
  no_temp(dir)
  if what then assert(read(plot) == what, "the plot file changed") end
end
same_file_refused(dir .. "/./t.svg") -- the plot file does not exist yet
write(plot, "the user's own plot\n")
same_file_refused(dir .. "/./t.svg", "the user's own plot\n")
assert(shell(string.format("cd '%s' && ln -s t.svg link.csv && ln -s t2.svg dangling.csv",
                           dir)))
same_file_refused(dir .. "/link.csv", "the user's own plot\n")
plot = dir .. "/t2.svg"
same_file_refused(dir .. "/dangling.csv")
assert(shell(string.format("test -L '%s/link.csv' && test -L '%s/dangling.csv'", dir, dir)),
       "a refused plot replaced a link")
for _, f in ipairs { "t.svg", "link.csv", "dangling.csv" } do assert(os.remove(dir .. "/" .. f)) end

-- ---- a study saved through a link to nothing --------------------------------
assert(shell(string.format("cd '%s' && mkdir sub && ln -s sub/saved.h5 saved.h5", dir)))
assert(small:save(dir .. "/saved.h5") == dir .. "/saved.h5")
assert(shell(string.format("test -L '%s/saved.h5' && test -f '%s/sub/saved.h5'", dir, dir)),
       "the study was not saved where the link points")
assert(uq.load(dir .. "/saved.h5"):mean("y", 2) == small:mean("y", 2), "loaded through the link")
assert(shell(string.format("rm -r '%s/sub' '%s/saved.h5'", dir, dir)))

-- ---- names a CSV quotes ------------------------------------------------------
local odd = uq.montecarlo(function(a, b) return a + b end,
                          { uq.normal(0, 1, 'a,"1"'), uq.uniform(0, 1, '"b"') },
                          { samples = 3, seed = 1 })
local samples = dir .. "/odd.csv"
odd:write_samples(samples)
if not shell("python3 -c 'import csv' 2>/dev/null") then
  print("file_targets: the CSV header check skipped: no python3 with its csv module")
else
  local py = io.popen(string.format("python3 -c 'import csv, sys; rows = list(csv.reader(" ..
                                    "open(sys.argv[1], newline=\"\"))); print(len(rows)); " ..
                                    "print(\"\\n\".join(rows[0]))' '%s'", samples))
  local rows = py:read("n")
  py:read("l")
  local header = py:read("a")
  py:close()
  assert(rows == 4, "rows: " .. tostring(rows))
  assert(header == 'sample\nstate\nxi:a,"1"\nxi:"b"\na,"1"\n"b"\ny\n', header)
end
assert(os.remove(samples))

for _, f in ipairs { old_h5, old_csv, old_svg, old_plot_csv } do assert(os.remove(f)) end
assert(listing(dir) == "", "left over: " .. listing(dir))
assert(os.remove(dir))
print("file_targets: size limits, a full disk, pipes, plot targets, links and quoted names")
