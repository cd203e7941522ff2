-- Gravity on (g = 9.81 m/s², the paper's g = 0): the PD baseline holds the smooth
-- reference with a steady error that gravity causes; the learned feedforward absorbs
-- gravity, and the final errors |e_i(T)| fall over the trials.
--
-- cosim examples/gravity.lua [TRIALS] [T]        (defaults 10 and 4 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 10
local T = tonumber(arg[2]) or 4
local options = { T = T, smooth = true, plant = { g = 9.81 } }
print(string.format("Gravity g = 9.81: PD baseline, then %d AILC trials, T = %g s", trials, T))
M.print_header()
options.learning = false
local base = M.stats(M.closed_loop(options):run())
M.print_row("PD", base)
options.learning, options.memory = true, cosim.output .. "/memory.csv"
local sys = M.closed_loop(options)
local rows, labelled = {}, { { label = 0, row = base } }
for k = 1, trials do
  rows[k] = M.stats(sys:run())
  labelled[#labelled + 1] = { label = k, row = rows[k] }
  M.print_row(tostring(k), rows[k])
end
M.write_summary("summary.csv", labelled)
M.plot_norms("errors_per_trial.svg", "Gravity on: error norms per trial", rows)
