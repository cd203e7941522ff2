-- Reaching the paper's goal: its Section 4 task (constant target θd = (0.1, 0.4, 0)
-- from θ(0) = 0, the paper's gains and disturbances, T = 10 s, h = 0.25 ms) learned
-- five ways for TRIALS trials, with the PD baseline for reference:
--   paper law                eqs. 10-18 as printed;
--   shaping                  reference_rise_time = 2 s: the controller tracks a quintic
--                            from the measured θ(0) to θd (assumption A4 holds);
--   shaping + Q-filter       the same with the zero-phase Q-filter at 20 Hz;
--   PD-type                  γp = 300 N m/rad on every joint (the learned term also
--                            integrates −γp e over the trials);
--   PD-type + Q-filter       the same with the Q-filter at 20 Hz.
-- Prints the per-trial RMS errors and, per way, cosim.convergence's verdict for each
-- joint (asymptotic ratio of ‖e_{k+1}‖/‖e_k‖ over the last 3 trials), the growth per
-- trial of the learned command's sample-to-sample alternation (the Nyquist burst) and
-- the peak command; writes goal_trials.csv, goal_summary.csv, goal_rms_e1..3.svg (RMS
-- e_i per trial, log axis), goal_theta2.svg (θ2 of the last trial against θd) and
-- goal_arm.html (the arm in 3D: the first trial and each way's last, over the target).
-- e_i is the controller's error: against θd, or against the shaped reference (θd
-- itself from the rise time on).
--
-- cosim examples/goal.lua [TRIALS] [T]        (defaults 15 and 10 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 15
local T = tonumber(arg[2]) or 10
local ways = require("laws")
local recorded = { "ctrl.tau_ilc1", "ctrl.tau_ilc2", "ctrl.tau_ilc3", "ctrl.theta_ref2" }

print(string.format("The paper's task, %d trials of T = %g s, five learning laws (output in %s)", trials, T, cosim.output))
local baseline = M.stats(M.closed_loop{ T = T, learning = false }:run())
print(string.format("PD baseline: RMS e = %.3e %.3e %.3e rad, max|tau0| = %.2f %.2f %.2f N m", baseline.rms_e1,
  baseline.rms_e2, baseline.rms_e3, baseline.max_tau1, baseline.max_tau2, baseline.max_tau3))

local per_trial = { way = {}, trial = {}, rms_e1 = {}, rms_e2 = {}, rms_e3 = {}, max_tau = {} }
local summary = { way = {}, rms_e1_first = {}, rms_e2_first = {}, rms_e3_first = {}, rms_e1_last = {}, rms_e2_last = {},
  rms_e3_last = {}, verdict_e1 = {}, verdict_e2 = {}, verdict_e3 = {}, ratio_e1 = {}, ratio_e2 = {}, ratio_e3 = {},
  burst_growth = {}, max_tau = {} }
local rms_series = { {}, {}, {} }
local theta2_series = {}
local arm_trials = {}
for w, way in ipairs(ways) do
  local sys = M.closed_loop{ T = T, learning = true, ctrl = way.ctrl, decimation = 1, record = recorded,
    memory = string.format("%s/memory_%d.csv", cosim.output, w), stations = true }
  local kept, peak = {}, 0
  for k = 1, trials do
    kept[k] = sys:run()
    local s = M.stats(kept[k])
    local max_tau = math.max(s.max_tau1, s.max_tau2, s.max_tau3)
    peak = math.max(peak, max_tau)
    local n = #per_trial.way + 1
    per_trial.way[n], per_trial.trial[n], per_trial.max_tau[n] = way.name, k, max_tau
    for i = 1, 3 do per_trial["rms_e" .. i][n] = s["rms_e" .. i] end
  end
  local n = #summary.way + 1
  summary.way[n], summary.max_tau[n] = way.name, peak
  local burst = 0
  local line = string.format("%-20s", way.name)
  for i = 1, 3 do
    local c = cosim.convergence(kept, "ctrl.e" .. i, { command = "ctrl.tau_ilc" .. i })
    summary["rms_e" .. i .. "_first"][n], summary["rms_e" .. i .. "_last"][n] = c.rms[1], c.rms[#c.rms]
    summary["verdict_e" .. i][n], summary["ratio_e" .. i][n] = c.verdict, c.asymptotic
    burst = math.max(burst, c.burst_growth)
    line = line .. string.format("  e%d %.2e -> %.2e %-10s (x%.4f%s)", i, c.rms[1], c.rms[#c.rms], c.verdict, c.asymptotic,
      c.monotone and ", monotone" or "")
    local ks = {}
    for k = 1, trials do ks[k] = k end
    rms_series[i][#rms_series[i] + 1] = { name = way.name, x = ks, y = c.rms }
  end
  summary.burst_growth[n] = burst
  print(line .. string.format("  burst x%.3f/trial, peak |tau0| %.2f N m", burst, peak))
  local last = kept[trials]
  if w == 1 then arm_trials[1] = { trial = kept[1], label = "trial 1 (" .. way.name .. ")" } end
  arm_trials[#arm_trials + 1] = { trial = last, label = string.format("%s, trial %d", way.name, trials) }
  theta2_series[#theta2_series + 1] = { name = way.name, x = last:column("time"), y = last:column("plant.theta2") }
  if way.ctrl.reference_rise_time and #theta2_series == 2 then
    theta2_series.shaped = { name = "shaped reference", x = last:column("time"), y = last:column("ctrl.theta_ref2"), dashed = true }
  end
  kept = nil
  collectgarbage()
end

local function columns(t, order)
  local list = {}
  for _, name in ipairs(order) do list[#list + 1] = { name = name, values = t[name] } end
  return list
end
cosim.write_table("goal_trials.csv", columns(per_trial, { "way", "trial", "rms_e1", "rms_e2", "rms_e3", "max_tau" }))
cosim.write_table("goal_summary.csv", columns(summary, { "way", "rms_e1_first", "rms_e1_last", "verdict_e1", "ratio_e1",
  "rms_e2_first", "rms_e2_last", "verdict_e2", "ratio_e2", "rms_e3_first", "rms_e3_last", "verdict_e3", "ratio_e3",
  "burst_growth", "max_tau" }))
for i = 1, 3 do
  local flat = {}
  for k = 1, trials do flat[k] = baseline["rms_e" .. i] end
  local series = rms_series[i]
  series[#series + 1] = { name = "PD baseline", x = series[1].x, y = flat, dashed = true }
  cosim.plot{ file = string.format("goal_rms_e%d.svg", i), title = string.format("RMS e%d per trial, five learning laws", i),
    xlabel = "trial", ylabel = string.format("RMS e%d (rad)", i), log = true, series = series }
end
local time = theta2_series[1].x
local target = {}
for j = 1, #time do target[j] = M.target[2] end
theta2_series[#theta2_series + 1] = theta2_series.shaped
theta2_series.shaped = nil
theta2_series[#theta2_series + 1] = { name = "theta_d2", x = time, y = target, dashed = true }
cosim.plot{ file = "goal_theta2.svg", title = string.format("theta2 in trial %d against theta_d2", trials),
  xlabel = "t (s)", ylabel = "theta2 (rad)", series = theta2_series }
cosim.view(M.arm_view("goal_arm.html", arm_trials, "The paper's task learned five ways, in 3D", 5))
print("wrote " .. cosim.output .. "/goal_summary.csv, goal_trials.csv, the figures and goal_arm.html")
