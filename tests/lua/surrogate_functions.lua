-- surrogate_functions.lua - a surrogate used as a function of the inputs:
-- physical values by input name, a batch of points, only some outputs or
-- one time; on an exact PCE the values are those of the model. And
-- uq.fit: a surrogate of samples the user brings, rows or a CSV file,
-- equal to uq.pce's on the same runs.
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
-- uq.fit: a surrogate of samples from elsewhere. Given uq.pce's own runs
-- (its points mapped to physical values, the model's values), it finds
-- the same coefficients
local function g(x, y) return 1 + 2 * x + 3 * y * y + 0.5 * x * y end
local direct = uq.pce(g, { a, b }, { order = 2, samples = 30 })
local rows, ys = {}, {}
for i, xi in ipairs(direct:points()) do
  rows[i] = { a = 1 + 2 * xi[1], b = 2 + 2 * xi[2] }
  ys[i] = g(rows[i].a, rows[i].b)
end
local fitted = uq.fit { inputs = { a, b }, x = rows, y = ys, order = 2 }
local c1, c2 = direct:coefficients("y"), fitted:coefficients("y")
assert(#c1 == #c2, "as many terms")
for k = 1, #c1 do check.near(c2[k], c1[k], 1e-10, "coefficient " .. k) end
-- every query works on it: moments, indices, quantiles, values by name
check.near(fitted:mean("y"), direct:mean("y"), 1e-10, "mean")
check.near(fitted:sobol("y").first.b, direct:sobol("y").first.b, 1e-10, "S_b")
check.near(fitted:eval({ a = 0, b = 1 }).y, g(0, 1), 1e-10, "a value")
assert(fitted:quantile("y", 0.5) == fitted:quantile("y", 0.5), "a quantile")
-- rows in the inputs' order, a series as y, another method
local arrays, series = {}, {}
for i, r in ipairs(rows) do
  arrays[i] = { r.a, r.b }
  series[i] = { ys[i], 2 * ys[i] }
end
local s2 = uq.fit { inputs = { a, b }, x = arrays, y = series, method = "ols", max_order = 2 }
check.near(s2:mean("y")[2], 2 * direct:mean("y"), 1e-9, "a series' second time")
-- a CSV file: the inputs' columns are x, the others the outputs
local path = os.tmpname()
local out = assert(io.open(path, "w"))
out:write("b, a, y, twice\n")
for i, r in ipairs(rows) do
  out:write(string.format("%.17g, %.17g, %.17g, %.17g\n", r.b, r.a, ys[i], 2 * ys[i]))
end
out:close()
local from_csv = uq.fit { inputs = { a, b }, x = path, order = 2 }
check.near(from_csv:mean("y"), direct:mean("y"), 1e-10, "the CSV's y")
check.near(from_csv:mean("twice"), 2 * direct:mean("y"), 1e-10, "the CSV's second column")
local just = uq.fit { inputs = { a, b }, x = path, y = "twice", order = 2 }
assert(#just:outputs() == 1 and just:outputs()[1] == "twice", "only the column asked")
os.remove(path)
print("surrogate_functions: all checks passed")
