-- coverage.lua - how often a surrogate's 95% probability interval covers
-- the truth, by repetition: the four-branch series system
-- (tests/lua/four_branch.lua, P = 4.457e-3 by polar integration), the
-- default method on `runs` LHS runs of seeds 1 .. reps, its probability
-- with the default interval (200 refits, the local error, 10^5 draws)
-- unrefined and, when refined = 1, refined by the default budget (as many
-- runs again). Prints each repeat and the counts. Asserts nothing.
--
--   mavuq bench/coverage.lua [reps=100] [runs=500] [refined=1]

package.path = (arg[0]:match("^(.*/)") or "./") .. "../tests/lua/?.lua;"
  .. (arg[0]:match("^(.*/)") or "./") .. "../scenarios/?.lua;" .. package.path
local seed = require "seed"
local fb = require "four_branch"
local reps = tonumber(seed.setting("reps", "100"))
local runs = tonumber(seed.setting("runs", "500"))
local refined = seed.setting("refined", "1") == "1"
io.stdout:setvbuf("line")
uq.quiet(true)

local P = fb.exact
print(string.format("four-branch series system, P = %.6e (polar integration); %d repeats of "
                    .. "%d runs", P, reps, runs))
local plain, better, spent, t0 = 0, 0, {}, uq.clock()
for rep = 1, reps do
  local r = uq.pce(fb.g, fb.inputs, { samples = runs, seed = rep })
  local p, lo, hi = r:probability("y", "<", 0, { refine = 0 })
  local ok = lo <= P and P <= hi
  plain = plain + (ok and 1 or 0)
  local line = string.format("%3d  plain %.3e [%.3e, %.3e] %s", rep, p, lo, hi,
                             ok and "covers" or "MISSES")
  if refined then
    local q, qlo, qhi, how = r:probability("y", "<", 0)
    local qok = qlo <= P and P <= qhi
    better = better + (qok and 1 or 0)
    spent[#spent + 1] = how.runs
    line = line .. string.format("  refined %.3e [%.3e, %.3e] %s by %d runs (%s)", q, qlo, qhi,
                                 qok and "covers" or "MISSES", how.runs, how.refine)
  end
  print(line)
end
table.sort(spent)
print(string.format("plain: %d of %d intervals cover P", plain, reps))
if refined then
  print(string.format("refined: %d of %d intervals cover P; runs added: median %d, most %d",
                      better, reps, spent[(#spent + 1) // 2], spent[#spent]))
end
print(string.format("in %.0f s", uq.clock() - t0))
