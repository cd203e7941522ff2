-- The learning-gain sweep's campaign, shared by examples/sweep_gains.lua (one task
-- of a Dask sweep) and examples/sweep_gains_parallel.lua (the same sweep on one
-- machine's threads): the PD baseline, then `trials` AILC trials with the paper's
-- observer gains Γ = (10, 6, 13) and derivative/learning gains Kd = (60, 40, 40)
-- scaled by gamma_scale and kd_scale.

local M = require("manipulator")
local G = {}

-- Runs the campaign of params p; memory is its trial-memory file. Returns the labelled
-- per-trial rows (label 0: the baseline) and the last trial.
function G.campaign(p, memory)
  local gamma, kd = { 10, 6, 13 }, { 60, 40, 40 }
  local ctrl = {}
  for i = 1, 3 do
    ctrl["gamma" .. i] = gamma[i] * (p.gamma_scale or 1)
    ctrl["kd" .. i] = kd[i] * (p.kd_scale or 1)
  end
  local options = { T = p.T or 10, ctrl = ctrl, learning = false }
  local labelled = { { label = 0, row = M.stats(M.closed_loop(options):run()) } }
  options.learning, options.memory = true, memory
  local sys = M.closed_loop(options)
  local last
  for k = 1, p.trials or 15 do
    last = sys:run()
    labelled[#labelled + 1] = { label = k, row = M.stats(last) }
  end
  return labelled, last
end

return G
