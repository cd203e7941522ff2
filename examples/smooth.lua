-- A smooth reference that starts at θ(0): a quintic rise to θd = (0.1, 0.4, 0) over
-- 2 s, then hold (T = 4 s), so assumption A4 holds. Here the paper's law converges:
-- the errors fall trial after trial.
--
-- cosim examples/smooth.lua [TRIALS] [T]        (defaults 10 and 4 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 10
local T = tonumber(arg[2]) or 4
local sys = M.closed_loop{ T = T, learning = true, smooth = true, memory = cosim.output .. "/memory.csv" }
print(string.format("Smooth reference: %d trials, T = %g s", trials, T))
M.print_header()
local rows, labelled = {}, {}
for k = 1, trials do
  local trial = sys:run()
  rows[k] = M.stats(trial)
  labelled[k] = { label = k, row = rows[k] }
  M.print_row(tostring(k), rows[k])
  if k == trials then trial:csv("last_trial.csv") end
end
M.write_summary("summary.csv", labelled)
M.plot_norms("errors_per_trial.svg", "Smooth reference: error norms per trial", rows)
