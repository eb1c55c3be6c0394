-- four_branch.lua - the four-branch series system (Waarts 2000; Echard,
-- Gayton and Lemaire 2011 with k = 6), a limit state of two standard
-- normal inputs with kinks where its branches meet, for tests of a
-- surrogate's probabilities: require "four_branch" gives { g = the limit
-- state, inputs = its two inputs, exact = P(g < 0) }.
--
-- P(g < 0) is integrated in polar coordinates, independently of mavuq:
-- on each of 1000 rays the radii where g changes sign are found by a scan
-- (step 0.02 up to radius 12) and bisection, and the standard normal's
-- mass beyond radius r along a ray, exp(-r^2 / 2), is exact; the midpoint
-- rule over the angle gives 4.4573315e-3, within 1e-8 of 4000 rays.
local s2 = math.sqrt(2)
local function g(a, b)
  return math.min(3 + (a - b)^2 / 10 - (a + b) / s2, 3 + (a - b)^2 / 10 + (a + b) / s2,
                  (a - b) + 6 / s2, (b - a) + 6 / s2)
end

local function exact(rays, dr, rmax)
  local total = 0
  for i = 1, rays do
    local th = 2 * math.pi * (i - 0.5) / rays
    local c, s = math.cos(th), math.sin(th)
    local function h(r) return g(r * c, r * s) end
    local prev, start, r = h(0), 0, 0
    while r < rmax do
      local v = h(r + dr)
      if (v < 0) ~= (prev < 0) then
        local lo, hi = r, r + dr
        for _ = 1, 50 do
          local mid = (lo + hi) / 2
          if (h(mid) < 0) == (prev < 0) then lo = mid else hi = mid end
        end
        local x = (lo + hi) / 2
        if v < 0 then
          start = x
        else
          total = total + (math.exp(-start^2 / 2) - math.exp(-x^2 / 2)) / rays
        end
      end
      prev, r = v, r + dr
    end
    if prev < 0 then total = total + math.exp(-start^2 / 2) / rays end
  end
  return total
end

return { g = g, inputs = { uq.normal(0, 1, "x1"), uq.normal(0, 1, "x2") },
         exact = exact(1000, 0.02, 12) }
