-- copula.lua - dependent inputs in a Gaussian copula (uq.correlate), against
-- independent facts:
--   * the sample correlation of 10^5 correlated normals lies within 3
--     standard errors, (1 - rho^2) / sqrt(n), of R;
--   * inputs of other distributions keep their marginals (mean and variance
--     within 5 standard errors of the closed forms), and their Spearman
--     rank correlation is (6 / pi) asin(rho / 2), that of the copula;
--   * a linear model y = a' x of correlated normals has the PCE mean a' mu
--     and variance a' Sigma a (Sigma = D R D) to 1e-10, by regression and
--     by projection; the first-order indices are those of the independent
--     germs in Cholesky order, and the group's closed index is that of the
--     inputs together;
--   * uq.fit on data of a linear model in correlated inputs gives back the
--     coefficients uq.pce finds on the function (1e-10);
--   * a scenario's ensemble runs with the correlated values (the wind it
--     records at t = 0 is the random wind velocity);
--   * matrices that are no correlation, and misuses, are refused, naming
--     what is wrong.
local check = require "check"
local near, refused = check.near, check.refused
local N = 100000
local sqrt, asin, pi = math.sqrt, math.asin, math.pi

local function moments(x)
  local n, s = #x, 0
  for i = 1, n do s = s + x[i] end
  local m, v = s / n, 0
  for i = 1, n do v = v + (x[i] - m) ^ 2 end
  return m, v / (n - 1)
end

local function correlation(x, y)
  local mx, vx = moments(x)
  local my, vy = moments(y)
  local c = 0
  for i = 1, #x do c = c + (x[i] - mx) * (y[i] - my) end
  return c / (#x - 1) / sqrt(vx * vy)
end

-- ranks 1..n of the values of x (no ties in continuous draws)
local function ranks(x)
  local order = {}
  for i = 1, #x do order[i] = i end
  table.sort(order, function(a, b) return x[a] < x[b] end)
  local r = {}
  for k, i in ipairs(order) do r[i] = k end
  return r
end

-- ---- correlated normals ---------------------------------------------------
local R = { { 1, 0.6, -0.3 }, { 0.6, 1, 0.2 }, { -0.3, 0.2, 1 } }
local mu, sd = { 1, 0, -1 }, { 2, 1, 0.5 }
local a, b, c = uq.correlate({ uq.normal(mu[1], sd[1], "a"), uq.normal(mu[2], sd[2], "b"),
                               uq.normal(mu[3], sd[3], "c") }, R)
local mc = uq.montecarlo(function(x, y, z) return { x, y, z } end, { a, b, c },
                         { samples = N, seed = 3 })
local draws = { mc:sample("y", 1), mc:sample("y", 2), mc:sample("y", 3) }
for i = 1, 3 do
  for j = i + 1, 3 do
    local r, se = correlation(draws[i], draws[j]), (1 - R[i][j] ^ 2) / sqrt(N)
    print(string.format("copula: corr(x%d, x%d) = %.4f, R = %.2f, %.2f standard errors away",
                        i, j, r, R[i][j], math.abs(r - R[i][j]) / se))
    near(r, R[i][j], 3 * se, string.format("corr(x%d, x%d)", i, j))
  end
end

-- ---- other marginals: kept, with the copula's rank correlation -----------
local rho, al, be = 0.7, 2, 5
local g, w = uq.correlate({ uq.gamma(2, 1.5, "g"), uq.beta(al, be, 0, 1, "w") },
                          { { 1, rho }, { rho, 1 } })
local pair = uq.montecarlo(function(x, y) return { x, y } end, { g, w },
                           { samples = N, seed = 5 })
local gx, wx = pair:sample("y", 1), pair:sample("y", 2)
local gm, gv = moments(gx)
local wm, wv = moments(wx)
near(gm, 3, 5 * sqrt(4.5 / N), "gamma's mean")
near(gv, 4.5, 5 * 4.5 * sqrt((2 + 6 / 2) / N), "gamma's variance") -- kurtosis excess 6 / k
local bvar = al * be / ((al + be) ^ 2 * (al + be + 1))
local excess = 6 * ((al - be) ^ 2 * (al + be + 1) - al * be * (al + be + 2)) /
               (al * be * (al + be + 2) * (al + be + 3))
near(wm, al / (al + be), 5 * sqrt(bvar / N), "beta's mean")
near(wv, bvar, 5 * bvar * sqrt((2 + excess) / N), "beta's variance")
local spearman = correlation(ranks(gx), ranks(wx))
print(string.format("copula: Spearman(gamma, beta) = %.4f, (6/pi) asin(rho/2) = %.4f", spearman,
                    6 / pi * asin(rho / 2)))
near(spearman, 6 / pi * asin(rho / 2), 3 / sqrt(N - 1), "Spearman's rank correlation")

-- ---- the PCE of a linear model ---------------------------------------------
local coef = { 1.5, -2, 3 }
local e = uq.uniform(0, 1, "e") -- independent of the copula
local function linear(x, y, z, u) return coef[1] * x + coef[2] * y + coef[3] * z + u end
local mean, var = 0.5, 1 / 12
for i = 1, 3 do
  mean = mean + coef[i] * mu[i]
  for j = 1, 3 do var = var + coef[i] * sd[i] * R[i][j] * sd[j] * coef[j] end
end
local fits = {
  regression = uq.pce(linear, { a, b, c, e }, { order = 2, samples = 60 }),
  projection = uq.pce(linear, { a, b, c, e }, { order = 1, design = "tensor" }),
}
-- first-order indices of the germs: x = mu + D L xi, so germ k carries
-- (sum_i a_i sd_i L_ik)^2 of the variance
local L = { { 1, 0, 0 }, { R[2][1], sqrt(1 - R[2][1] ^ 2), 0 } }
L[3] = { R[3][1], (R[3][2] - R[3][1] * R[2][1]) / L[2][2] }
L[3][3] = sqrt(1 - L[3][1] ^ 2 - L[3][2] ^ 2)
for how, p in pairs(fits) do
  near(p:mean("y"), mean, 1e-10, how .. " mean")
  near(p:std("y") ^ 2, var, 1e-10, how .. " variance a' Sigma a")
  local s = p:sobol("y")
  for k, name in ipairs({ "a", "b", "c" }) do
    local part = 0
    for i = k, 3 do part = part + coef[i] * sd[i] * L[i][k] end
    near(s.first[name], part ^ 2 / var, 1e-10, how .. " first-order index of germ " .. name)
  end
  assert(#s.groups == 1 and table.concat(s.groups[1].inputs, ",") == "a,b,c", "one group")
  near(s.groups[1].closed, 1 - 1 / 12 / var, 1e-10, how .. " the group's closed index")
  local x = p:eval { a = 0.3, b = -1.2, c = 0.1, e = 0.25 }.y
  near(x, linear(0.3, -1.2, 0.1, 0.25), 1e-10, how .. " eval at physical values")
end
for how, p in pairs(fits) do
  print(string.format("copula: %s: PCE variance %.15g, a' Sigma a %.15g, difference %.2g", how,
                      p:std("y") ^ 2, var, math.abs(p:std("y") ^ 2 - var)))
end

-- ---- uq.fit on data from correlated inputs --------------------------------
local rows, ys = {}, {}
for i = 1, 40 do
  rows[i] = { a = draws[1][i], b = draws[2][i], c = draws[3][i], e = (i - 0.5) / 40 }
  ys[i] = linear(rows[i].a, rows[i].b, rows[i].c, rows[i].e)
end
local data = uq.fit { inputs = { a, b, c, e }, x = rows, y = ys, order = 2 }
local want = fits.regression:coefficients("y")
local got = data:coefficients("y")
for k = 1, #want do near(got[k], want[k], 1e-10, "uq.fit coefficient " .. k) end

-- ---- a scenario's ensemble --------------------------------------------------
local vx, vy = uq.correlate({ uq.normal(2, 0.5, "vx"), uq.normal(-1, 0.3, "vy") },
                            { { 1, -0.8 }, { -0.8, 1 } })
local s = uq.scenario {
  plant = uq.plant.quadrotor {}, controller = uq.controller.openloop {},
  disturbance = uq.disturbance.wind { velocity = { vx, vy, 0 } }, duration = 0.01,
}
assert(s:inputs()[1].correlation.vy == -0.8, "s:inputs() gives the correlation")
local n = 2000
local ens = s:montecarlo { samples = n, outputs = { "wind_x", "wind_y" } }
local r, se = correlation(ens:sample("wind_x", 0), ens:sample("wind_y", 0)), (1 - 0.64) / sqrt(n)
near(r, -0.8, 3 * se, "the ensemble's recorded wind correlation")

-- ---- refusals ---------------------------------------------------------------
local function two() return { uq.normal(0, 1), uq.normal(0, 1) } end
refused({ "R[1][2] is 0.5 but R[2][1] is 0.4", "symmetric" }, uq.correlate, two(),
        { { 1, 0.5 }, { 0.4, 1 } })
refused({ "R[2][2]", "expected 1 on the diagonal", "0.9" }, uq.correlate, two(),
        { { 1, 0.5 }, { 0.5, 0.9 } })
refused({ "R[1][2]", "strictly between -1 and 1", "got 1" }, uq.correlate, two(),
        { { 1, 1 }, { 1, 1 } })
refused({ "positive definite", "-0.8" }, uq.correlate,
        { uq.normal(0, 1), uq.normal(0, 1), uq.normal(0, 1) },
        { { 1, 0.9, 0.9 }, { 0.9, 1, -0.9 }, { 0.9, -0.9, 1 } })
refused({ "R: expected 2 rows" }, uq.correlate, two(), { { 1, 0 } })
refused({ "R[2]: expected 2 numbers, got 3" }, uq.correlate, two(), { { 1, 0 }, { 0, 1, 0 } })
refused({ "R[2][1]: expected a number, got string" }, uq.correlate, two(),
        { { 1, 0 }, { "x", 1 } })
refused({ "inputs: expected 2 to 512 random inputs, got 1" }, uq.correlate, { uq.normal(0, 1) },
        { { 1 } })
refused({ "inputs[2]: expected a random input", "got number" }, uq.correlate,
        { uq.normal(0, 1), 3 }, { { 1, 0 }, { 0, 1 } })
local x = uq.normal(0, 1, "x")
refused({ "inputs[2]: the same random input as inputs[1]" }, uq.correlate, { x, x },
        { { 1, 0 }, { 0, 1 } })
refused({ "inputs[1]: expected a random input itself", "affine function" }, uq.correlate,
        { 2 * x, uq.normal(0, 1) }, { { 1, 0 }, { 0, 1 } })
refused({ "inputs[1] ('a') is in the copula of an earlier uq.correlate" }, uq.correlate,
        { a, uq.normal(0, 1) }, { { 1, 0 }, { 0, 1 } })
-- the same inputs again replace their copula
uq.correlate({ g, w }, { { 1, -0.2 }, { -0.2, 1 } })
local again = uq.montecarlo(function(u, v) return u + v end, { g, w }, { samples = 20 })
assert(again, "a copula replaced")
print("copula: all checks passed")
