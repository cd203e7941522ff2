-- The paper's law against the controller's robustifications over many trials, on the
-- smooth reference: a Q-filter (zero-phase low-pass on the stored profiles), a
-- forgetting factor, and a projection bound on δ̂. The paper's law lets a
-- Nyquist-rate burst grow at the start of each trial (see the peak command); the
-- Q-filter removes it.
--
-- cosim examples/robust.lua [TRIALS] [T]        (defaults 30 and 2 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 30
local T = tonumber(arg[2]) or 2
local variants = {
  { name = "paper law", ctrl = {} },
  { name = "Q-filter 20 Hz", ctrl = { q_filter_cutoff = 20.0 } },
  { name = "forgetting 0.05", ctrl = { forgetting = 0.05 } },
  { name = "projection 0.02", ctrl = { delta_hat_max = 0.02 } },
}
local k_axis, rms_series, peak_series = {}, {}, {}
for k = 1, trials do k_axis[k] = k end
print(string.format("Robustifications: %d trials each, T = %g s, smooth reference", trials, T))
print(string.format("%-18s %12s %12s %12s %14s", "variant", "RMS e2 (1)", "RMS e2 (5)", "RMS e2 (last)", "peak |t02| last"))
for v, variant in ipairs(variants) do
  local sys = M.closed_loop{ T = T, learning = true, smooth = true, ctrl = variant.ctrl,
    memory = string.format("%s/memory_%d.csv", cosim.output, v) }
  local rms, peak = {}, {}
  for k = 1, trials do
    local r = M.stats(sys:run())
    rms[k], peak[k] = r.rms_e2, r.max_tau2
  end
  print(string.format("%-18s %12.3e %12.3e %12.3e %14.3f", variant.name, rms[1], rms[math.min(5, trials)], rms[trials], peak[trials]))
  rms_series[v] = { name = variant.name, x = k_axis, y = rms }
  peak_series[v] = { name = variant.name, x = k_axis, y = peak }
end
cosim.plot{ file = "rms_e2_per_trial.svg", title = "RMS e2 per trial", xlabel = "trial", ylabel = "RMS e2 (rad)",
  log = true, series = rms_series }
cosim.plot{ file = "peak_tau2_per_trial.svg", title = "Peak elbow command per trial", xlabel = "trial",
  ylabel = "max |tau02| (N m)", series = peak_series }
