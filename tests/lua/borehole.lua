-- borehole.lua - the borehole function (Harper and Gupta 1983), a closed
-- form of 8 inputs with their usual distributions, for tests of
-- surrogates: require "borehole" gives { f = the function, inputs = the
-- random inputs in its argument order }.
local pi = math.pi
local function f(rw, r, Tu, Hu, Tl, Hl, L, Kw)
  local lg = math.log(r / rw)
  return 2 * pi * Tu * (Hu - Hl) / (lg * (1 + 2 * L * Tu / (lg * rw^2 * Kw) + Tu / Tl))
end
return { f = f,
         inputs = { uq.normal(0.10, 0.0161812, "rw"), uq.lognormal(7.71, 1.0056, "r"),
                    uq.uniform(63070, 115600, "Tu"), uq.uniform(990, 1110, "Hu"),
                    uq.uniform(63.1, 116, "Tl"), uq.uniform(700, 820, "Hl"),
                    uq.uniform(1120, 1680, "L"), uq.uniform(9855, 12045, "Kw") } }
