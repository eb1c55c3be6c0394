-- paper_table2.lua - the seed's Table 2: for v in {0.5, 1, 2} m/s and
-- phi_max in {10, 20, 30} deg, the gust of Eq. 27 with six standard-normal
-- germs, a PCE of the five performance indexes from 300 Latin-hypercube
-- runs, its order chosen by the leave-one-out error among those the runs
-- fit with two runs a term (1..3 in six germs), for two tunings of the
-- MPC: DESIGN section 5's (the default) and the preset seed_table2 that
-- seed_calibrated.lua fits to this table. Prints each index as mean +- std
-- under both tunings beside the seed's value and the ratios ours / seed,
-- counts the means within 25 % of the seed's, and writes the table as CSV.
-- The fits keep the five indexes alone (outputs): a fit's caution is
-- about one of them, and is printed under its cell.
--
--   mavuq scenarios/paper_table2.lua [quick] [variant=seed] [out=DIR]
--
-- "quick" flies two cells with 60 runs (orders 1 and 2) under both
-- tunings, checks the PCE means against a small Monte Carlo and that the
-- preset's RMSEs, fitted to the seed's, lie nearer them than the default's;
-- ctest runs it so.

package.path = (arg[0]:match("^(.*/)") or "./") .. "?.lua;" .. package.path
local seed = require "seed"

local quick = seed.flag("quick")
local variant = seed.setting("variant", "corrected")
local dir = seed.out_dir()
local samples, cells = 300, seed.table2
if quick then samples, cells = 60, { seed.table2[4], seed.table2[6] } end
local tunings = { { name = "default", label = "DESIGN 5" },
                  { name = "seed_table2", label = "seed_table2", preset = "seed_table2" } }
local orders = seed.orders_for(#seed.scenario(1, 30, variant):inputs(), samples)

local csv_path = dir .. "/paper_table2.csv"
local csv = assert(io.open(csv_path, "w"))
local header = { "v", "phi_max" }
for _, t in ipairs(tunings) do
  header[#header + 1] = t.name .. "_order"
  header[#header + 1] = t.name .. "_loo"
end
for _, m in ipairs(seed.metrics) do
  for _, t in ipairs(tunings) do
    header[#header + 1] = string.format("%s_%s_mean", m, t.name)
    header[#header + 1] = string.format("%s_%s_std", m, t.name)
  end
  header[#header + 1] = m .. "_seed"
  for _, t in ipairs(tunings) do header[#header + 1] = string.format("%s_ratio_%s", m, t.name) end
end
csv:write(table.concat(header, ","), "\n")

print(string.format("Table 2, gust variant %q, PCE from %d LHS runs a cell and tuning (order by "
                    .. "LOO among %s)", variant, samples, table.concat(orders, ", ")))
print("  DESIGN 5:    uq.controller.mpc {}, DESIGN section 5's tuning (the default)")
print("  seed_table2: uq.controller.mpc { preset = \"seed_table2\" }, fitted to this table by "
      .. "seed_calibrated.lua")
print(string.format("  %-16s %-22s %-22s %9s %23s", "index", "DESIGN 5", "seed_table2", "seed",
                    "ours / seed"))
print(string.format("  %-16s %-22s %-22s %9s %10s %12s", "", "mean +- std", "mean +- std", "",
                    "DESIGN 5", "seed_table2"))

local within = { 0, 0 }  -- means within 25 % of the seed's, by tuning
local nearer = 0         -- RMSE means of the preset nearer the seed's than the default's
for _, cell in ipairs(cells) do
  local v, phi = cell[1], cell[2]
  local row, fits = { v, phi }, {}
  for i, t in ipairs(tunings) do
    local s = seed.scenario(v, phi, variant, t.preset)
    local runs = s:pce { order = 1, samples = samples, seed = 1, outputs = seed.metrics }
    local p, order, loo = seed.best_order(runs, orders, seed.metrics)
    fits[i] = { scenario = s, pce = p, order = order, loo = loo, caution = p.warning }
    table.move({ order, loo }, 1, 2, #row + 1, row)
  end
  print(string.format("v = %g m/s, phi_max = %d deg (order, LOO: DESIGN 5 %d, %.4f; seed_table2 "
                      .. "%d, %.4f)", v, phi, fits[1].order, fits[1].loo, fits[2].order,
                      fits[2].loo))
  for k, m in ipairs(seed.metrics) do
    local theirs, text, ratio = cell[2 + k], {}, {}
    for i, f in ipairs(fits) do
      local mean, std = f.pce:mean(m), f.pce:std(m)
      table.move({ mean, std }, 1, 2, #row + 1, row)
      text[i] = string.format("%9.4f +- %-9.4f", mean, std)
      ratio[i] = mean / theirs
      if seed.within_25(mean, theirs) then within[i] = within[i] + 1 end
    end
    table.move({ theirs, ratio[1], ratio[2] }, 1, 3, #row + 1, row)
    print(string.format("  %-16s %-22s %-22s %9.4f %10.2f %12.2f", seed.metric_labels[k], text[1],
                        text[2], theirs, ratio[1], ratio[2]))
    if k <= 3 and math.abs(ratio[2] - 1) < math.abs(ratio[1] - 1) then nearer = nearer + 1 end
  end
  for i, f in ipairs(fits) do
    if f.caution then print(string.format("  %s fit check: %s", tunings[i].label, f.caution)) end
  end
  for k = 1, #row do row[k] = string.format("%.6g", row[k]) end
  csv:write(table.concat(row, ","), "\n")
  if quick then -- the PCE means agree with Monte Carlo within its error
    for i, f in ipairs(fits) do
      local mc = f.scenario:montecarlo { samples = seed.sanitized and 100 or 200, seed = 7,
                                         outputs = seed.metrics }
      for _, m in ipairs(seed.metrics) do
        local mean, se = mc:mean(m)
        seed.check(math.abs(f.pce:mean(m) - mean) <= 4 * se + 1e-12,
                   string.format("%s, %s: PCE mean %g, MC %g +- %g", tunings[i].label, m,
                                 f.pce:mean(m), mean, se))
      end
    end
  end
end
csv:close()
local n = 5 * #cells
print(string.format("means within 25 %% of the seed's: DESIGN 5 %d of %d, seed_table2 %d of %d",
                    within[1], n, within[2], n))
-- the preset is seed_calibrated.lua's fit to the seed's indexes at the
-- gust's nominal values; DESIGN section 5's tuning was chosen without them
seed.check(nearer == 3 * #cells, string.format("the preset's RMSE means nearer the seed's than "
                                               .. "the default's in %d of %d", nearer, 3 * #cells))
seed.check(seed.check_file(csv_path, table.concat(header, ",")) == #cells + 1, "one line per cell")
print("table written to " .. csv_path)
