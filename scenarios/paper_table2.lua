-- paper_table2.lua - the seed's Table 2: for v in {0.5, 1, 2} m/s and
-- phi_max in {10, 20, 30} deg, the gust of Eq. 27 with six standard-normal
-- germs, a PCE of the five performance indexes from 300 Latin-hypercube
-- runs, its order chosen by the leave-one-out error among 1..4. Prints each
-- index as mean +- std beside the seed's value and writes the table as CSV.
--
--   mavuq scenarios/paper_table2.lua [quick] [variant=seed] [out=DIR]
--
-- "quick" flies two cells with 40 runs (orders 1 and 2) and checks the PCE
-- moments against a small Monte Carlo; ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local variant = seed.setting("variant", "corrected")
local dir = seed.out_dir()
local samples, orders = 300, { 1, 2, 3, 4 }
local cells = seed.table2
if quick then
  samples, orders = 40, { 1, 2 }
  cells = { seed.table2[4], seed.table2[6] }
end

local csv_path = dir .. "/paper_table2.csv"
local csv = assert(io.open(csv_path, "w"))
local header = { "v", "phi_max", "order", "loo" }
for _, m in ipairs(seed.metrics) do
  header[#header + 1] = m .. "_mean"
  header[#header + 1] = m .. "_std"
  header[#header + 1] = "seed_" .. m
end
csv:write(table.concat(header, ","), "\n")

print(string.format("Table 2, gust variant %q, PCE from %d LHS runs (order by LOO among %s)",
                    variant, samples, table.concat(orders, ", ")))
print(string.format("%5s %6s %5s   %-24s %-24s %-24s %-24s %-24s", "v", "phi", "order",
                    table.unpack(seed.metric_labels)))
for _, cell in ipairs(cells) do
  local v, phi = cell[1], cell[2]
  local s = seed.scenario(v, phi, variant)
  local runs = s:pce { order = 1, samples = samples, seed = 1, outputs = {} }
  local p, order, loo = seed.best_order(runs, orders, seed.metrics)
  local row, text, ref = { v, phi, order, loo }, {}, {}
  for k, m in ipairs(seed.metrics) do
    local mean, std = p:mean(m), p:std(m)
    table.move({ mean, std, cell[2 + k] }, 1, 3, #row + 1, row)
    text[k] = string.format("%9.4f +- %-8.4f", mean, std)
    ref[k] = string.format("%9.4f", cell[2 + k])
  end
  print(string.format("%5.1f %6d %5d   %-24s %-24s %-24s %-24s %-24s", v, phi, order,
                      table.unpack(text)))
  print(string.format("%-21s%-24s %-24s %-24s %-24s %-24s", "            seed", table.unpack(ref)))
  for k = 1, #row do row[k] = string.format("%.6g", row[k]) end
  csv:write(table.concat(row, ","), "\n")
  if quick then -- the PCE moments agree with Monte Carlo within its error
    local mc = s:montecarlo { samples = 200, seed = 7, outputs = {} }
    for _, m in ipairs(seed.metrics) do
      local mean, se = mc:mean(m)
      seed.check(math.abs(p:mean(m) - mean) <= 4 * se + 1e-12,
                 string.format("%s: PCE mean %g, MC %g +- %g", m, p:mean(m), mean, se))
    end
  end
end
csv:close()
seed.check(seed.check_file(csv_path, table.concat(header, ",")) == #cells + 1, "one line per cell")
print("table written to " .. csv_path)
