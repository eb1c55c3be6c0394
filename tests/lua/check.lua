-- check.lua - what the Lua tests share: near() and refused() assertions.
local check = {}

-- got within tol of want, or an error naming what.
function check.near(got, want, tol, what)
  assert(math.abs(got - want) <= tol,
         string.format("%s: got %.17g, want %.17g (tol %g)", what, got, want, tol))
end

-- f(...) raises an error whose message contains every string of want.
function check.refused(want, f, ...)
  local ok, msg = pcall(f, ...)
  assert(not ok, "accepted, wanted an error with: " .. table.concat(want, " | "))
  for _, w in ipairs(want) do
    assert(msg:find(w, 1, true), string.format("message %q lacks %q", msg, w))
  end
end

return check
