-- No Lua error crosses the core: a model written in Lua that raises, or
-- whose state table raises when it is filled, fails its samples with the
-- model's message in a two-thread ensemble, the ensemble and the state go
-- on, and the BLAS's thread count is what it was (1 while the ensemble
-- ran). A nested run in a
-- coroutine, collected while the outer run goes on, is no use after free
-- (the models of a run call Lua on the run's own thread).

local check = require "check"
uq.quiet(true)

local q = uq.plant.quadrotor { position = { 0, 0, 10 } }
local w = math.sqrt(q.mass * q.g / (4 * q.k_f))
q.rotor_speeds = { w, w, w, w }
local hold = uq.controller.openloop { speed = { w, w, w, w } }

local flaky = uq.disturbance.define {
  name = "flaky", params = { { name = "x", default = 0 } },
  force = function(t, state, p)
    if p.x > 0 and t > 0.2 then error("the model gave up at x = " .. p.x) end
    if p.x < -1 then -- the next filling of the state table raises
      state.t = nil
      setmetatable(state, { __newindex = function() error("no writing") end })
    end
    return 0, 0, 0
  end }

local blas = uq.blas_threads()
-- with OpenBLAS (the set-up installs it) the count is found, also when mavuq
-- is loaded by the stock interpreter's require
if os.getenv("MAVUQ_BLAS") == "openblas" then
  assert(blas > 0, "uq.blas_threads() found no OpenBLAS")
end
local s = uq.scenario { plant = q, controller = hold, duration = 0.5,
                        disturbance = flaky { x = uq.normal(0, 1, "x") } }
local mc = s:montecarlo { samples = 40, seed = 2, threads = 2, outputs = { "rz" } }
assert(uq.blas_threads() == blas, "BLAS threads " .. uq.blas_threads() .. ", before " .. blas)
-- the BLAS's threads while an ensemble runs, seen by a model on the
-- calling thread's state (a copy on another thread has no uq)
local during
local probe = uq.disturbance.define { name = "blas_probe",
  force = function() during = uq.blas_threads() return 0, 0, 0 end }
uq.scenario { plant = q, controller = hold, duration = 0.01, disturbance = probe {} }:montecarlo { samples = 2, threads = 1, outputs = { "rz" } }
assert(blas == 0 or during == 1, "the BLAS ran on " .. tostring(during) .. " threads in the ensemble")
assert(uq.blas_threads() == blas, "BLAS threads " .. uq.blas_threads() .. " after, before " .. blas)
local fails = mc:failures()
assert(#fails > 5 and mc.done + #fails == 40, #fails .. " failures, " .. mc.done .. " done")
local raised, metatable = 0, 0
for _, f in ipairs(fails) do
  assert(f.reason:find("flaky: force:", 1, true), f.reason)
  if f.reason:find("the model gave up at x = ", 1, true) then raised = raised + 1 end
  if f.reason:find("no writing", 1, true) then metatable = metatable + 1 end
end
assert(raised > 0 and metatable > 0 and raised + metatable == #fails,
       string.format("%d raised, %d by the state table", raised, metatable))
print(string.format("flaky model: %d of 40 samples failed (%d raised, %d through the state " ..
                    "table), BLAS threads %d before and after", #fails, raised, metatable, blas))
-- the state is fine: the good samples have their numbers, and runs go on
check.near(mc:mean("rz", 0.5), 10, 1e-9, "the done samples hover")
assert(uq.simulate { plant = q, controller = hold, duration = 0.1 }.status == "completed")

-- a nested run in a coroutine, its thread collected during the outer run
local zero = uq.disturbance.define { name = "zero", force = function() return 0, 0, 0 end }
local inner = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
                            duration = 0.001, disturbance = zero {} }
local n = 0
local outer = uq.disturbance.define { name = "outer", params = { { name = "x", default = 0 } },
  force = function()
    n = n + 1
    if n == 1 then coroutine.wrap(function() inner:run() end)()
    elseif n == 2 then collectgarbage() collectgarbage() end
    return 0, 0, 0
  end }
local nested = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.pid {},
                             disturbance = outer { x = uq.normal(0, 1) },
                             waypoints = { { 0, 0, 0 }, { 0, 0, 1 } }, speed = 1 }
local r = nested:montecarlo { samples = 2, outputs = { "rz" } }
assert(r.done == 2 and n > 2, tostring(r))
-- the nested run's model is called again after it, still on the right state
assert(inner:run().status == "completed")

-- a model whose force runs its own scenario again: each run has a Lua
-- thread, which Lua's count of C calls does not follow; the nesting is
-- bounded (8 deep) instead of overflowing the C stack, the innermost run
-- failing with the reason and every other one completing
local again, depth, deepest = nil, 0, 0
local recursive = uq.disturbance.define { name = "recursive", force = function(t)
  if t == 0 then
    depth = depth + 1
    deepest = math.max(deepest, depth)
    local run = again:run()
    if depth == 8 then
      assert(run.status == "failed" and run.reason:find("runs nested 9 deep", 1, true), run.reason)
    end
    depth = depth - 1
  end
  return 0, 0, 0
end }
again = uq.scenario { plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
                      duration = 0.002, disturbance = recursive {} }
assert(again:run().status == "completed" and deepest == 8, "deepest " .. deepest)
print("lua errors: ok")
