-- One point of the learning-gain sweep (examples/sweep_gains.toml): the paper's
-- campaign with Γ and Kd scaled by params gamma_scale and kd_scale (examples/lib/
-- gains.lua), `trials` AILC trials of T s after the PD baseline. Writes
-- summary.parquet and summary.csv (one row per trial, trial 0 the baseline) and the
-- last trial as last_trial.parquet. As a task:
--   cosim run examples/sweep_gains.lua --params '{"gamma_scale": 2, "kd_scale": 1}' --output out/sweep_gains

local M = require("manipulator")
local G = require("gains")
local labelled, last = G.campaign(cosim.params, cosim.output .. "/memory.csv")
last:parquet("last_trial.parquet")
M.write_summary("summary.parquet", labelled)
M.write_summary("summary.csv", labelled)
