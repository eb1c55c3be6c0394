-- surrogate_functions.lua - a surrogate used as a function of the inputs:
-- physical values by input name, a batch of points, only some outputs or
-- one time. On an exact PCE the values are those of the model.
local check = require "check"
local a, b = uq.normal(1, 2, "a"), uq.uniform(0, 4, "b")
local function model(x, y) return 1 + 2 * x + 3 * y * y end
local p = uq.pce(function(x, y) return { model(x, y), x - y } end, { a, b }, { order = 2 })

-- by name, in physical values: the model's value (the PCE is exact)
local at = p:eval { a = 2, b = 3 }
check.near(at.y[1], model(2, 3), 1e-10, "y at a = 2, b = 3")
check.near(at.y[2], 2 - 3, 1e-10, "the second time")
-- the same point in germ space: a = 1 + 2 xi, b = 2 + 2 xi
local germ = p:eval { 0.5, 0.5 }
check.near(germ.y[1], at.y[1], 1e-12, "germ and physical points agree")
-- a batch is the points one by one
local points = { { a = 2, b = 3 }, { a = -1, b = 0.5 }, { 0, 0 } }
local many = p:eval(points)
assert(#many == 3, "one table per point")
for i, x in ipairs(points) do
  local one = p:eval(x)
  for k = 1, 2 do check.near(many[i].y[k], one.y[k], 1e-12, "batch point " .. i) end
end
check.near(many[2].y[1], model(-1, 0.5), 1e-10, "batch point 2 is the model's")
-- one time of a series: a number; the outputs asked only
local t2 = p:eval({ a = 2, b = 3 }, { t = 2 })
check.near(t2.y, -1, 1e-10, "y at t = 2")
local only = p:eval({ a = 2, b = 3 }, { outputs = { "y" }, t = 1 })
local keys = 0
for _ in pairs(only) do keys = keys + 1 end
assert(keys == 1 and math.abs(only.y - model(2, 3)) < 1e-10, "only y")
print("surrogate_functions: all checks passed")
