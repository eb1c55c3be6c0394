-- layering.lua SOURCE_DIR: the include graph of the project.
--   * lua/: the files include each other's headers without a circle (a
--     file and its header are one node);
--   * no file outside core/ includes a core-private header (one in core/
--     itself rather than core/include/);
--   * a plugin (plugins/*/) includes of the project only <mavuq/plugin.h>
--     and the private headers of its own directory.
local root = assert(arg[1], "usage: layering.lua SOURCE_DIR")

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

local sources = {}
for _, f in ipairs(files("*.c")) do sources[#sources + 1] = f end
for _, f in ipairs(files("*.h")) do sources[#sources + 1] = f end

local private = {}
for _, f in ipairs(sources) do
  local name = f:match("^core/([^/]+%.h)$")
  if name then private[name] = true end
end

local faults = {}
local edges, nodes = {}, {}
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
      nodes[from] = true
      nodes[to] = true
      if from ~= to then
        edges[from] = edges[from] or {}
        edges[from][to] = true
      end
    end
  end
end

-- a circle among the lua/ nodes, by depth-first search
local state, path = {}, {}
local function visit(n)
  state[n] = "open"
  path[#path + 1] = n
  for m in pairs(edges[n] or {}) do
    if state[m] == "open" then
      local i = #path
      while path[i] ~= m do i = i - 1 end
      faults[#faults + 1] = "a circle in lua/: " .. table.concat(path, " -> ", i) .. " -> " .. m
    elseif not state[m] then
      visit(m)
    end
  end
  path[#path] = nil
  state[n] = "done"
end
local names = {}
for n in pairs(nodes) do names[#names + 1] = n end
table.sort(names)
for _, n in ipairs(names) do if not state[n] then visit(n) end end

local count = 0
for _, list in pairs(edges) do for _ in pairs(list) do count = count + 1 end end
print(string.format("layering: %d files read, %d modules and %d arrows in lua/", #sources,
                    #names, count))
for _, f in ipairs(faults) do print("  " .. f) end
assert(#faults == 0, #faults .. " layering faults")
print("layering: no circle in lua/, no core-private header outside core/, plugins on "
      .. "<mavuq/plugin.h> alone")
