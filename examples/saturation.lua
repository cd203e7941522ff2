-- The paper's scenario with the input saturation of eq. (2) on at τ̄0 = 6 N m: the
-- commands τ0i may exceed it (reported before saturation), the torques reaching the
-- plant (tau_sat) never do.
--
-- cosim examples/saturation.lua [TRIALS] [T]        (defaults 5 and 10 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 5
local T = tonumber(arg[2]) or 10
local sys = M.closed_loop{ T = T, learning = true, memory = cosim.output .. "/memory.csv",
  plant = { saturation = true, tau0_bar = 6.0 } }
print(string.format("Saturation at 6 N m: %d trials, T = %g s", trials, T))
M.print_header()
local rows = {}
for k = 1, trials do
  rows[k] = M.stats(sys:run())
  M.print_row(tostring(k), rows[k])
  local applied = math.max(rows[k].max_tau_sat1, rows[k].max_tau_sat2, rows[k].max_tau_sat3)
  print(string.format("          largest torque applied after saturation: %.3f N m", applied))
  assert(applied <= 6.0, "saturation exceeded")
end
M.plot_norms("errors_per_trial.svg", "Saturation on: error norms per trial", rows)
