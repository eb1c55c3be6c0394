-- readme_transcripts.lua README MAVUQ BUILD_DIR: every session the README
-- shows (a fenced block with "mavuq> " lines) is replayed: its input lines
-- go to `mavuq -i` in a fresh directory where build/ is the build tree,
-- and what the shell prints must be the block, line for line (leading
-- blanks aside, as tabs in tracebacks show as spaces). A comment
--   <!-- transcript: unchecked ... -->
-- before a block runs it without comparing what it prints.

local readme, mavuq, build = assert(arg[1]), assert(arg[2]), assert(arg[3])

local blocks, block, mark, last = {}, nil, nil, nil
for line in io.lines(readme) do
  if block then
    if line:match("^```") then
      blocks[#blocks + 1] = { lines = block, mark = mark }
      block, mark = nil, nil
    else
      block[#block + 1] = line
    end
  elseif line:match("^```") then
    block = {}
    mark = last and last:match("^<!%-%- transcript: (%a+)")
  end
  if line ~= "" then last = line end
end

local function quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end
local function trim(s) return (s:gsub("^%s+", ""):gsub("%s+$", "")) end

local replayed, failed = 0, 0
for i, b in ipairs(blocks) do
  local input, expected, session = {}, {}, false
  for _, l in ipairs(b.lines) do
    local text = l:match("^mavuq> (.*)$") or l:match("^   >> (.*)$")
    if l:match("^mavuq> ") then session = true end
    if text then input[#input + 1] = text end
    if l ~= "$ build/mavuq" then expected[#expected + 1] = l end
  end
  if session then
    local dir = os.tmpname()
    os.remove(dir)
    assert(os.execute("mkdir " .. quote(dir) .. " && ln -s " .. quote(build) .. " " ..
                      quote(dir .. "/build")))
    local f = assert(io.open(dir .. "/input.lua", "w"))
    f:write(table.concat(input, "\n"), "\n")
    f:close()
    local p = assert(io.popen("cd " .. quote(dir) .. " && MAVUQ_HISTORY= MAVUQ_INIT= " ..
                              quote(mavuq) .. " -E -i < input.lua 2>&1"))
    local got = {}
    for l in p:lines() do got[#got + 1] = l end
    p:close()
    os.execute("rm -rf " .. quote(dir))
    if got[#got] == "mavuq> " then got[#got] = nil end -- the prompt at the end of input
    if not (expected[1] or ""):match("^mavuq %d") then -- the block leaves the banner out
      while got[1] and not got[1]:match("^mavuq> ") do table.remove(got, 1) end
    end
    replayed = replayed + 1
    if b.mark ~= "unchecked" then
      for k = 1, math.max(#got, #expected) do
        local g, e = trim(got[k] or ""), trim(expected[k] or "")
        g = g:gsub("%(Lua 5%.4%.%d+%)", "(Lua 5.4)")
        e = e:gsub("%(Lua 5%.4%.%d+%)", "(Lua 5.4)")
        if g ~= e then
          print(string.format("block %d (its line %d): the README says\n  %s\nthe shell " ..
                              "printed\n  %s", i, k, tostring(expected[k]), tostring(got[k])))
          failed = failed + 1
          break
        end
      end
    end
  end
end
print(string.format("readme_transcripts: %d sessions replayed, %d differ", replayed, failed))
assert(replayed > 0 and failed == 0)
