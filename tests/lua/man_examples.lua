-- man_examples.lua - the examples of mavuq(7) run and print what the page
-- says. The page marks them with comments before .EX:
--   .\" ex: begin NAME   a new session (fresh globals) named NAME
--   (no mark)            continues the session before it
--   .\" ex: unchecked    runs, its output is not compared (help, plots)
--   .\" ex: pending      needs what a test cannot give (a plugin built
--                        by hand); not run
--   .\" ex: skip         not Lua (shell lines, messages); not run
-- In a checked example every "--> text" (a Lua comment) is a line that the
-- example's prints must produce, in order.
--
--   mavuq man_examples.lua PAGE

local page = assert(arg[1], "usage: man_examples.lua PAGE")

-- The text of a roff line as the reader sees it.
local function unescape(line)
  local map = { ["\\-"] = "-", ["\\(dq"] = '"', ["\\(aq"] = "'", ["\\(ha"] = "^",
                ["\\(ti"] = "~", ["\\e"] = "\\", ["\\&"] = "", ["\\(en"] = "-" }
  return (line:gsub("\\%(%a%a", map):gsub("\\[%-e&]", map))
end

-- The examples, in order: { mark, name, code, expected = { lines } }.
local examples, mark, name = {}, nil, nil
local inside, code, expected
for line in io.lines(page) do
  local m, n = line:match('^%.\\" ex: (%a+)%s*(%S*)')
  if m then
    mark, name = m, n
  elseif line == ".EX" then
    inside, code, expected = true, {}, {}
  elseif line == ".EE" and inside then
    examples[#examples + 1] = { mark = mark, name = name, code = table.concat(code, "\n"),
                                expected = expected }
    inside, mark = false, nil
  elseif inside then
    local text = unescape(line)
    code[#code + 1] = text
    local want = text:match("%-%-> (.*)$")
    if want then expected[#expected + 1] = want end
  end
end

-- The sessions: the code of their examples run as one chunk (the page reads
-- as one script per session: a local of one example serves the next), with
-- the lines the checked ones must print.
local sessions = {}
for i, ex in ipairs(examples) do
  if ex.mark == "begin" then
    sessions[#sessions + 1] = { name = ex.name, code = {}, expected = {}, examples = 0 }
  end
  if ex.mark ~= "skip" and ex.mark ~= "pending" then
    local s = assert(sessions[#sessions], "example " .. i .. " comes before any 'ex: begin'")
    local checked = ex.mark ~= "unchecked"
    s.code[#s.code + 1] = string.format("__checked(%s)\n%s", checked, ex.code)
    for _, line in ipairs(checked and ex.expected or {}) do s.expected[#s.expected + 1] = line end
    s.examples = s.examples + 1
  end
end

local failures, count = 0, 0
for _, s in ipairs(sessions) do
  local printed, on = {}, true
  local env = setmetatable({}, { __index = _G })
  env.__checked = function(flag) on = flag end
  env.print = function(...)
    local parts = table.pack(...)
    for k = 1, parts.n do parts[k] = tostring(parts[k]) end
    local text = table.concat(parts, "\t", 1, parts.n)
    for line in (text .. "\n"):gmatch("(.-)\n") do -- a print of several lines
      if on then printed[#printed + 1] = line end
    end
  end
  local chunk, err = load(table.concat(s.code, "\n"), "=" .. s.name, "t", env)
  local ok, msg = chunk ~= nil, err
  if chunk then ok, msg = pcall(chunk) end
  local problem
  if not ok then
    problem = "raised: " .. tostring(msg)
  else
    for k = 1, math.max(#printed, #s.expected) do
      if printed[k] ~= s.expected[k] then
        problem = string.format("output line %d: printed %q, the page says %q", k,
                                printed[k] or "(nothing)", s.expected[k] or "(nothing)")
        break
      end
    end
  end
  count = count + s.examples
  if problem then
    failures = failures + 1
    print(string.format("session %s: %s", s.name, problem))
  end
end
print(string.format("%d sessions of %d examples run, %d failed", #sessions, count, failures))
if failures > 0 then os.exit(1) end
