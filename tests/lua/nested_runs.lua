-- nested_runs.lua - a run started from inside a Lua model's call (on a
-- coroutine, while an ensemble's run is under way), then a full garbage
-- collection, must leave the ensemble's own Lua state alive: every Lua
-- model runs on the state of its own run, never on one a nested run
-- replaced. ctest runs it with freed memory filled in (ASAN_OPTIONS), so
-- that a use after free would crash the sanitizer build.
local Q, PID = uq.plant.quadrotor, uq.controller.pid
local zero = uq.disturbance.define { name = "zero", force = function() return 0, 0, 0 end }
local inner = uq.scenario { plant = Q {}, controller = uq.controller.openloop {},
                            duration = 0.001, disturbance = zero {} }
local n = 0
local outer = uq.disturbance.define { name = "outer", params = { { name = "x", default = 0 } },
  force = function()
    n = n + 1
    if n == 1 then coroutine.wrap(function() inner:run() end)()
    elseif n == 2 then collectgarbage() collectgarbage() end
    return 0, 0, 0
  end }
local s = uq.scenario { plant = Q {}, controller = PID {}, disturbance = outer { x = uq.normal(0, 1) },
                        waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1 }
local r = s:montecarlo { samples = 2, outputs = { "rz" } }
assert(r.done == 2 and n > 2, tostring(r))
-- the nested run's model is called again after it, still on the right state
assert(inner:run().status == "completed")
print("nested_runs: all checks passed")
