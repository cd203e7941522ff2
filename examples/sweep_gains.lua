-- One point of the learning-gain sweep (examples/sweep_gains.toml): the paper's
-- campaign, the PD baseline then `trials` AILC trials, with the observer gains Γ and
-- the derivative/learning gains Kd scaled from the paper's by params gamma_scale and
-- kd_scale. Writes summary.parquet (and summary.csv), one row per trial, trial 0 the
-- baseline. Run as a task: cosim run examples/sweep_gains.lua --params
-- '{"gamma_scale": 2, "kd_scale": 1, "trials": 15, "T": 10}' --output out/sweep_gains

local M = require("manipulator")
local p = cosim.params
local trials, T = p.trials or 15, p.T or 10
local gamma, kd = { 10, 6, 13 }, { 60, 40, 40 }
local ctrl = {}
for i = 1, 3 do
  ctrl["gamma" .. i] = gamma[i] * (p.gamma_scale or 1)
  ctrl["kd" .. i] = kd[i] * (p.kd_scale or 1)
end
local options = { T = T, ctrl = ctrl, learning = false }
local labelled = { { label = 0, row = M.stats(M.closed_loop(options):run()) } }
options.learning, options.memory = true, cosim.output .. "/memory.csv"
local sys = M.closed_loop(options)
for k = 1, trials do
  local trial = sys:run()
  labelled[#labelled + 1] = { label = k, row = M.stats(trial) }
  if k == trials then trial:parquet("last_trial.parquet") end
end
M.write_summary("summary.parquet", labelled)
M.write_summary("summary.csv", labelled)
