-- readme_fresh_clone.lua README MAVUQ BUILD_DIR SOURCE_DIR: the fresh-clone
-- transcript of the README (the fenced block after
--   <!-- transcript: fresh clone -->
-- ) is what scripts/run.sh prints. Its first lines are the clone and
-- `sh scripts/run.sh`; the rest are lines of the main job's output in
-- order, "…" standing for any number of lines left out (the set-up and
-- the build among them). The scenarios run.sh runs (its `build/mavuq ...`
-- lines) run here as it runs them, from a directory with the source's
-- scenarios and this build, and every line shown must be among what they
-- print, in that order; the scenario is stopped once it has printed them.

local readme, mavuq, build, source = assert(arg[1]), assert(arg[2]), assert(arg[3]),
                                      assert(arg[4])
local function quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end
local function trim(s) return (s:gsub("%s+$", "")) end

local block, marked = nil, false
for line in io.lines(readme) do
  if block then
    if line:match("^```") then break end
    block[#block + 1] = line
  elseif marked and line:match("^```") then
    block = {}
  elseif line ~= "" then
    marked = line == "<!-- transcript: fresh clone -->"
  end
end
assert(block, "README.md: no block after <!-- transcript: fresh clone -->")
assert(block[1] == "$ git clone <this repository> mavuq && cd mavuq", "line 1: " .. block[1])
assert(block[2] == "$ sh scripts/run.sh", "line 2: " .. tostring(block[2]))

local commands = {}
for line in io.lines(source .. "/scripts/run.sh") do
  local rest = line:match("^build/mavuq (.+)$")
  if rest then commands[#commands + 1] = rest end
end
assert(#commands > 0, "scripts/run.sh runs no build/mavuq command")

local dir = os.tmpname()
os.remove(dir)
assert(os.execute("mkdir " .. quote(dir) .. " && ln -s " .. quote(build) .. " " ..
                  quote(dir .. "/build") .. " && ln -s " .. quote(source .. "/scenarios") ..
                  " " .. quote(dir .. "/scenarios")))
-- The lines shown matched in order against got: nil, or what is missing.
local function unmatched(got)
  local at, gap = 1, false
  for k = 3, #block do
    local want = trim(block[k])
    if want == "…" then
      gap = true
    else
      local found
      for i = at, gap and #got or at do
        if got[i] == want then found = i break end
      end
      if not found then
        return string.format("README.md fresh-clone line %d is not printed %s:\n  %s\n"
                             .. "(next printed: %s)", k, gap and "after the lines before it"
                             or "next", want, tostring(got[at]))
      end
      at, gap = found + 1, false
    end
  end
end

-- The commands in order, until what they printed holds every line shown:
-- the one printing then is stopped (the lines after those shown need not
-- be made), the later ones do not run.
local got, missing, ran = {}, nil, 0
for _, c in ipairs(commands) do
  local p = assert(io.popen("cd " .. quote(dir) .. " && { MAVUQ_INIT= " .. quote(mavuq) ..
                            " -E " .. c .. " 2>&1 & echo \"pid $!\"; wait; }"))
  local pid = assert(p:read("l"):match("^pid (%d+)$"), "no pid")
  for l in p:lines() do
    got[#got + 1] = trim(l)
    missing = unmatched(got)
    if not missing then
      os.execute("kill " .. pid)
      break
    end
  end
  p:close()
  ran = ran + 1
  if not missing then break end
end
os.execute("rm -rf " .. quote(dir))
assert(not missing, missing)
print(string.format("fresh clone: %d lines of the README among the first %d the main job's "
                    .. "%d of %d scenarios printed", #block - 2, #got, ran, #commands))
