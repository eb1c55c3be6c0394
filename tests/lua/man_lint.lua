-- man_lint.lua - every man page renders as its source means:
--   groff -ww -z -man prints no warning (every kind of warning on);
--   the rendered text shows no request or macro name (".PP" put in the
--     middle of a line is printed, not obeyed);
--   no alternating-font macro (.BR, .BI, .IR, .RB, .RI, .IB) joins a word
--     to the punctuation before it: roff sets its arguments without spaces,
--     so `.BR r.warning ); for a` prints "r.warning);fora": a word after
--     ",", ";" or ")" goes in a quoted argument that starts with a space, or
--     after \& when the join is meant (`.BI t, \&columns`: "t,columns").
--
--   mavuq man_lint.lua GROFF PAGE...

local groff = assert(arg[1], "usage: man_lint.lua GROFF PAGE...")
assert(#arg >= 2, "usage: man_lint.lua GROFF PAGE...")

local function quote(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

local function output_of(command)
  local p = assert(io.popen(command .. " 2>&1"))
  local text = p:read("a")
  p:close()
  return text
end

-- The arguments of a macro line as roff splits them: at unescaped blanks,
-- a double-quoted argument kept whole ("" in it is one quote).
local function arguments(line)
  local args, i = {}, 1
  while i <= #line do
    local c = line:sub(i, i)
    if c == " " or c == "\t" then
      i = i + 1
    elseif c == '"' then
      local a, j = {}, i + 1
      while j <= #line do
        local ch = line:sub(j, j)
        if ch == '"' and line:sub(j + 1, j + 1) == '"' then
          a[#a + 1], j = '"', j + 2
        elseif ch == '"' then
          break
        else
          a[#a + 1], j = ch, j + 1
        end
      end
      args[#args + 1], i = table.concat(a), j + 1
    else
      local j = i
      while j <= #line and not line:sub(j, j):match("[ \t]") do
        j = j + (line:sub(j, j) == "\\" and 2 or 1)
      end
      args[#args + 1], i = line:sub(i, j - 1), j
    end
  end
  return args
end

local requests = {}
for name in ("TH SH SS PP LP P TP IP HP RS RE B I BR BI IR RB RI IB SM SB EX EE " ..
             "nf fi br sp in ft ne ad na UR UE MT ME"):gmatch("%S+") do
  requests[name] = true
end

local problems = 0
local function problem(fmt, ...)
  print(string.format(fmt, ...))
  problems = problems + 1
end

for i = 2, #arg do
  local page = arg[i]
  local warnings = output_of(quote(groff) .. " -ww -z -man " .. quote(page))
  if warnings ~= "" then problem("%s: groff -ww warns:\n%s", page, warnings) end

  local text = output_of(quote(groff) .. " -man -Tutf8 -P-c -P-b -P-o -P-u " .. quote(page))
  local n = 0
  for line in text:gmatch("[^\n]*") do
    n = n + 1
    for name in line:gmatch("%.(%a%a?)%f[%s%z]") do
      if requests[name] then
        problem("%s: rendered line %d shows the request .%s: %s", page, n, name, line)
      end
    end
  end

  n = 0
  for line in io.lines(page) do
    n = n + 1
    local macro, rest = line:match("^%.([BIR][BIR])%s+(.*)$")
    if macro and macro:sub(1, 1) ~= macro:sub(2, 2) then
      local args = arguments(rest)
      for k = 2, #args do
        if args[k - 1]:match("[,;)]$") and args[k]:match("^%w") then
          problem("%s:%d: .%s sets %q against %q without a space: %s", page, n, macro,
                  args[k - 1], args[k], line)
        end
      end
    end
  end
  print(string.format("%s: checked", page))
end
assert(problems == 0, problems .. " problem(s) in the man pages")
