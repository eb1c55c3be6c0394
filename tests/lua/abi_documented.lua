-- abi_documented.lua - the plugin ABI version the documentation states is
-- MQ_ABI_MAJOR.MQ_ABI_MINOR of <mavuq/plugin.h>: every statement of the
-- current version in mavuq-plugin(3), mavuq(7) and the README (each must
-- be found at least once, so that a reworded one is not passed over).
--
--   mavuq abi_documented.lua SOURCE_DIR

local root = assert(arg[1], "usage: abi_documented.lua SOURCE_DIR")

local function read(path)
  local f = assert(io.open(root .. "/" .. path))
  local text = f:read("a")
  f:close()
  return text
end

local header = read("core/include/mavuq/plugin.h")
local major = assert(header:match("#define MQ_ABI_MAJOR (%d+)"), "plugin.h: no MQ_ABI_MAJOR")
local minor = assert(header:match("#define MQ_ABI_MINOR (%d+)"), "plugin.h: no MQ_ABI_MINOR")
local want = major .. "." .. minor

-- file, what the statement is, its pattern (captures: major, minor); the
-- text is read with its lines joined by spaces
local statements = {
  { "man/mavuq-plugin.3", "VERSIONS: currently M and N", "currently (%d+) and (%d+)" },
  { "man/mavuq-plugin.3", "the loader's message", "this mavuq has ABI version (%d+)%.(%d+)" },
  { "man/mavuq.7", "uq.abi_version, uq.abi_minor", "uq%.abi_minor%)%s+\\%-\\%->%s+(%d+)%s+(%d+)" },
  { "man/mavuq.7", "a study file's attribute abi", "the plugin ABI, \\%(dq(%d+)%.(%d+)\\%(dq" },
  { "README.md", "The plugin ABI is M.N", "The plugin ABI is (%d+)%.(%d+)" },
}

local wrong = 0
for _, s in ipairs(statements) do
  local file, what, pattern = s[1], s[2], s[3]
  local text = read(file):gsub("\n", " ")
  local found = 0
  for ma, mi in text:gmatch(pattern) do
    found = found + 1
    local got = ma .. "." .. mi
    print(string.format("%s (%s): %s%s", file, what, got,
                        got == want and "" or ", but plugin.h says " .. want))
    if got ~= want then wrong = wrong + 1 end
  end
  if found == 0 then
    print(string.format("%s: no statement of the ABI version (%s) found", file, what))
    wrong = wrong + 1
  end
end
assert(wrong == 0, wrong .. " statement(s) of the ABI version differ from plugin.h's " .. want ..
       " or are missing")
print("abi_documented: every statement says " .. want)
