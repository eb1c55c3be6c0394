-- man_listings.lua - every listing a man page marks with
--   .\" listing: PATH
-- before its .EX block is the file PATH of the source tree, line for line,
-- once the roff escapes are read back.
--
--   mavuq man_listings.lua SOURCE_DIR PAGE...

local root = assert(arg[1], "usage: man_listings.lua SOURCE_DIR PAGE...")

local function unescape(line)
  local map = { ["\\-"] = "-", ["\\e"] = "\\", ["\\&"] = "" }
  return (line:gsub("\\%(aq", "'"):gsub("\\%(dq", '"'):gsub("\\[%-e&]", map))
end

local checked = 0
for i = 2, #arg do
  local page = arg[i]
  local path, inside, lines = nil, false, nil
  for line in io.lines(page) do
    local p = line:match('^%.\\" listing: (%S+)')
    if p then
      path = p
    elseif line == ".EX" and path then
      inside, lines = true, {}
    elseif line == ".EE" and inside then
      local want = {}
      for l in io.lines(root .. "/" .. path) do want[#want + 1] = l end
      for k = 1, math.max(#want, #lines) do
        assert(lines[k] == want[k], string.format("%s: the listing of %s differs at line %d:\n" ..
               "  page: %s\n  file: %s", page, path, k, tostring(lines[k]), tostring(want[k])))
      end
      print(string.format("%s: the listing of %s (%d lines) is the file", page, path, #want))
      checked = checked + 1
      inside, path = false, nil
    elseif inside then
      lines[#lines + 1] = unescape(line)
    end
  end
end
assert(checked > 0, "no listing found")
