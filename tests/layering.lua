-- layering.lua SOURCE_DIR OBJECT...: the include graph and the call graph of
-- the project.
--   * lua/: the files include each other's headers without a circle (a
--     file and its header are one node);
--   * core/ and lua/: no circle of calls between files, from nm of the
--     objects given (libmavuq's, the Lua binding's and the shell's): file
--     X calls file Y when X uses a global function that Y defines (static
--     functions stay in their file, and a header's inline code is its
--     includer's); each source file of core/ and lua/ has its object;
--   * no file in lua/ is longer than LUA_MAX_LINES;
--   * no file outside core/ includes a core-private header (one in core/
--     itself rather than core/include/);
--   * a plugin (plugins/*/) includes of the project only <mavuq/plugin.h>
--     and the private headers of its own directory.

-- The longest a file of lua/ may be: a file past it holds more than one
-- concept; split it.
local LUA_MAX_LINES = 600

local root = assert(arg[1], "usage: layering.lua SOURCE_DIR OBJECT...")
local objects = { table.unpack(arg, 2) }
assert(#objects > 0, "usage: layering.lua SOURCE_DIR OBJECT...: no object given")

local function files(pattern)
  local list = {}
  local p = assert(io.popen('find "' .. root .. '" -path "' .. root .. '/build*" -prune -o ' ..
                            '-name "' .. pattern .. '" -type f -print'))
  for line in p:lines() do list[#list + 1] = line:sub(#root + 2) end
  p:close()
  table.sort(list)
  return list
end

local function includes(path)
  local found = {}
  for line in io.lines(root .. "/" .. path) do
    local h = line:match('^%s*#%s*include%s+"([^"]+)"')
    if h then found[#found + 1] = h end
  end
  return found
end

local function sorted_keys(set)
  local list = {}
  for k in pairs(set) do list[#list + 1] = k end
  table.sort(list)
  return list
end

-- The knots of a directed graph (edges[from][to] = a label or true): its
-- strongly connected components of more than one node, as sets (Tarjan).
local function knots(edges)
  local index, low, stack, on, count, found = {}, {}, {}, {}, 0, {}
  local function connect(n)
    count = count + 1
    index[n], low[n] = count, count
    stack[#stack + 1], on[n] = n, true
    for _, m in ipairs(sorted_keys(edges[n] or {})) do
      if not index[m] then
        connect(m)
        low[n] = math.min(low[n], low[m])
      elseif on[m] then
        low[n] = math.min(low[n], index[m])
      end
    end
    if low[n] == index[n] then
      local members = {}
      repeat
        local m = table.remove(stack)
        on[m] = nil
        members[m] = true
      until m == n
      if next(members, next(members)) then found[#found + 1] = members end
    end
  end
  local nodes = {}
  for from, list in pairs(edges) do
    nodes[from] = true
    for to in pairs(list) do nodes[to] = true end
  end
  for _, n in ipairs(sorted_keys(nodes)) do if not index[n] then connect(n) end end
  return found
end

-- The shortest circle from start back to it inside the knot members, by
-- breadth-first search: its nodes, start first.
local function circle_through(edges, members, start)
  local before, queue, head, last = { [start] = false }, { start }, 1, nil
  while not last do
    local n = queue[head]
    head = head + 1
    for _, m in ipairs(sorted_keys(edges[n])) do
      if m == start then last = n break end
      if members[m] and before[m] == nil then
        before[m], queue[#queue + 1] = n, m
      end
    end
  end
  local path, n = {}, last
  while n ~= start do
    table.insert(path, 1, n)
    n = before[n]
  end
  table.insert(path, 1, start)
  return path
end

-- The circles of a directed graph, one per knot: the shortest through the
-- knot's first node by name, "a -> b (label) -> ... -> a", and the knot's
-- other nodes.
local function circles(edges)
  local found = {}
  for _, members in ipairs(knots(edges)) do
    local start = sorted_keys(members)[1]
    local path, text = circle_through(edges, members, start), start
    for i, n in ipairs(path) do
      local to = path[i + 1] or start
      local label = edges[n][to]
      text = text .. " -> " .. to .. (label == true and "" or " (" .. label .. ")")
      members[n] = nil
    end
    local rest = sorted_keys(members)
    if #rest > 0 then text = text .. "; in the same knot: " .. table.concat(rest, ", ") end
    found[#found + 1] = text
  end
  return found
end

local sources = {}
for _, f in ipairs(files("*.c")) do sources[#sources + 1] = f end
for _, f in ipairs(files("*.h")) do sources[#sources + 1] = f end

local private = {}
for _, f in ipairs(sources) do
  local name = f:match("^core/([^/]+%.h)$")
  if name then private[name] = true end
end

local faults = {}

-- ---- the include graph --------------------------------------------------
local include_edges = {}
for _, f in ipairs(sources) do
  local dir, base = f:match("^(.-)/?([^/]+)$")
  local top = f:match("^([^/]+)/")
  for _, h in ipairs(includes(f)) do
    if top ~= "core" and private[h] then
      faults[#faults + 1] = f .. " includes the core-private " .. h
    end
    if top == "plugins" and h ~= "mavuq/plugin.h" then
      local own = io.open(root .. "/" .. dir .. "/" .. h)
      if own then own:close() else
        faults[#faults + 1] = f .. ' includes "' .. h .. '": a plugin needs <mavuq/plugin.h> alone'
      end
    end
    if dir == "lua" and not h:find("/") then
      local from, to = base:gsub("%.[ch]$", ""), h:gsub("%.h$", "")
      include_edges[from] = include_edges[from] or {}
      if from ~= to then include_edges[from][to] = true end
    end
  end
end
for _, c in ipairs(circles(include_edges)) do
  faults[#faults + 1] = "a circle of includes in lua/: " .. c
end

-- ---- the call graph -------------------------------------------------------
-- An object's source file: the path under its target's directory
-- (CMakeFiles/<target>.dir/core/random.c.o is core/random.c).
local function source_of(object)
  local dir, base = object:match("([^/]+)/([^/]+%.c)%.o$")
  if dir and (dir == "core" or dir == "lua") then return dir .. "/" .. base end
end

local defined, used, compiled, command = {}, {}, {}, { "nm -A" }
for _, object in ipairs(objects) do
  local file = source_of(object)
  if file then
    compiled[file], used[file] = true, {}
    command[#command + 1] = '"' .. object .. '"'
  end
end
local p = assert(io.popen(table.concat(command, " ")))
for line in p:lines() do -- object:address kind symbol
  local object, kind, symbol = line:match("^(.-):%x*%s+(%a)%s+(%S+)$")
  local file = source_of(object)
  if kind == "T" then
    assert(not defined[symbol], symbol .. " is defined in both " .. tostring(defined[symbol])
           .. " and " .. file)
    defined[symbol] = file
  elseif kind == "U" then
    used[file][symbol] = true
  end
end
assert(p:close(), "nm failed on the objects")
for _, f in ipairs(sources) do
  if f:match("^core/[^/]+%.c$") or f:match("^lua/[^/]+%.c$") then
    if not compiled[f] then faults[#faults + 1] = f .. ": no object of it was given" end
  end
end

local call_edges, arrows = { core = {}, lua = {} }, 0
for _, file in ipairs(sorted_keys(used)) do
  local dir = file:match("^(%a+)/")
  for _, symbol in ipairs(sorted_keys(used[file])) do
    local to = defined[symbol]
    if to and to ~= file and to:match("^(%a+)/") == dir then
      local list = call_edges[dir][file] or {}
      call_edges[dir][file] = list
      if not list[to] then arrows = arrows + 1 end
      list[to] = list[to] or symbol
    end
  end
end
for _, dir in ipairs({ "core", "lua" }) do
  for _, c in ipairs(circles(call_edges[dir])) do
    faults[#faults + 1] = "a circle of calls in " .. dir .. "/: " .. c
  end
end

-- ---- the length of the files of lua/ ---------------------------------------
for _, f in ipairs(sources) do
  if f:match("^lua/") then
    local lines = 0
    for _ in io.lines(root .. "/" .. f) do lines = lines + 1 end
    if lines > LUA_MAX_LINES then
      faults[#faults + 1] = string.format("%s: %d lines, more than %d", f, lines, LUA_MAX_LINES)
    end
  end
end

local count = 0
for _, list in pairs(include_edges) do for _ in pairs(list) do count = count + 1 end end
print(string.format("layering: %d files read, %d arrows of includes in lua/; %d objects, "
                    .. "%d arrows of calls between files in core/ and lua/", #sources, count,
                    #objects, arrows))
for _, f in ipairs(faults) do print("  " .. f) end
assert(#faults == 0, #faults .. " layering faults")
print("layering: no circle of includes in lua/ nor of calls in core/ and lua/, no file of lua/ "
      .. "over " .. LUA_MAX_LINES .. " lines, no core-private header outside core/, plugins on "
      .. "<mavuq/plugin.h> alone")
