-- check.lua - what the Lua tests share: near() and refused() assertions, a
-- file's content, and the Ishigami function with its analytic indices.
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

-- The whole content of a file, as bytes.
function check.read(path)
  local f = assert(io.open(path, "rb"))
  local text = f:read("a")
  f:close()
  return text
end

-- The Ishigami function (a = 7, b = 0.1) of three inputs uniform on
-- [-pi, pi], with its analytic variance and Sobol shares:
--   V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2, V1 = (1 + b pi^4/5)^2 / 2,
--   V2 = a^2/8, V3 = 0, V13 = 8 b^2 pi^8 / 225, V12 = V23 = 0; mean a/2.
function check.ishigami()
  local pi, a, b = math.pi, 7, 0.1
  local V = a ^ 2 / 8 + b * pi ^ 4 / 5 + b ^ 2 * pi ^ 8 / 18 + 0.5
  return {
    f = function(x1, x2, x3)
      return math.sin(x1) + a * math.sin(x2) ^ 2 + b * x3 ^ 4 * math.sin(x1)
    end,
    inputs = { uq.uniform(-pi, pi, "x1"), uq.uniform(-pi, pi, "x2"), uq.uniform(-pi, pi, "x3") },
    mean = a / 2, V = V,
    S1 = 0.5 * (1 + b * pi ^ 4 / 5) ^ 2 / V, S2 = a ^ 2 / 8 / V, S13 = 8 * b ^ 2 * pi ^ 8 / 225 / V,
  }
end

return check
