-- The paper's Section 4 scenario (docs/model.md): 15 trials of the AILC law on
-- the rigid-flexible manipulator, constant target θd = (0.1, 0.4, 0) rad, the three
-- disturbances d1..d3, saturation off, θ(0) = 0, T = 10 s, h = 0.25 ms; and the PD
-- baseline the paper's "without AILC" figures use.
--
-- Prints a per-trial table and writes, under the output folder: summary.csv, the
-- trial CSVs of the baseline and of the first, a middle and the last AILC trial, and
-- the figures matching the paper's Figs 2-9 plus per-trial error norms, and the arm
-- in 3D: arm.html (the first, middle and last trial over the target pose; open it in a
-- browser) and arm.gif (the first trial ghosted under the last).
--
-- cosim examples/paper.lua [TRIALS] [T]        (defaults 15 and 10 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 15
local T = tonumber(arg[2]) or 10
local h = 2.5e-4
local target = M.target

print(string.format("Paper scenario: %d trials, T = %g s, h = %g s (output in %s)", trials, T, h, cosim.output))
M.print_header()
local baseline = M.closed_loop{ T = T, h = h, learning = false }:run()
baseline:csv("baseline.csv")
local base = M.stats(baseline)
M.print_row("PD", base)

local ailc = M.closed_loop{ T = T, h = h, learning = true, memory = cosim.output .. "/memory.csv", stations = true }
local rows, kept, labelled = {}, {}, { { label = 0, row = base } }
local middle = math.max(1, (trials + 1) // 2)
for k = 1, trials do
  local trial = ailc:run()
  rows[k] = M.stats(trial)
  labelled[#labelled + 1] = { label = k, row = rows[k] }
  M.print_row(tostring(k), rows[k])
  if k == 1 or k == middle or k == trials then
    kept[k] = trial
    trial:csv(string.format("trial%02d.csv", k))
  end
end
-- summary.csv: one row per trial, the baseline as trial 0.
M.write_summary("summary.csv", labelled)

-- Figures 2-4: θi against θid without learning; 5-7: with AILC, first, middle, last trial.
local time = baseline:column("time")
local function constant(v) local c = {} for j = 1, #time do c[j] = v end return c end
for i = 1, 3 do
  cosim.plot{ file = string.format("fig%d_theta%d_without_ailc.svg", 1 + i, i),
    title = string.format("Fig. %d: theta%d without AILC (PD baseline)", 1 + i, i),
    xlabel = "t (s)", ylabel = string.format("theta%d (rad)", i),
    series = { { name = "theta" .. i, x = time, y = baseline:column("plant.theta" .. i) },
               { name = "theta_d" .. i, x = time, y = constant(target[i]), dashed = true } } }
  local series = {}
  for _, k in ipairs({ 1, middle, trials }) do
    if kept[k] and (#series == 0 or series[#series].trial ~= k) then
      series[#series + 1] = { name = "trial " .. k, x = time, y = kept[k]:column("plant.theta" .. i), trial = k }
    end
  end
  series[#series + 1] = { name = "theta_d" .. i, x = time, y = constant(target[i]), dashed = true }
  cosim.plot{ file = string.format("fig%d_theta%d_with_ailc.svg", 4 + i, i),
    title = string.format("Fig. %d: theta%d with AILC", 4 + i, i),
    xlabel = "t (s)", ylabel = string.format("theta%d (rad)", i), series = series }
end

-- Figures 8-9: the deflection w(x, t) without and with AILC (last trial).
local positions = {}
for k = 1, 10 do positions[k] = 0.06 * k end
local function deflection(trial)
  local z = {}
  for k = 1, 10 do z[k] = trial:column(string.format("plant.w_%02d", k)) end
  return z
end
cosim.heatmap{ file = "fig8_deflection_without_ailc.svg", title = "Fig. 8: w(x, t) without AILC",
  xlabel = "t (s)", ylabel = "x (m)", label = "w (m)", x = time, y = positions, z = deflection(baseline) }
cosim.heatmap{ file = "fig9_deflection_with_ailc.svg", title = string.format("Fig. 9: w(x, t) with AILC, trial %d", trials),
  xlabel = "t (s)", ylabel = "x (m)", label = "w (m)", x = time, y = positions, z = deflection(kept[trials]) }

-- Per-trial error norms on a log axis, the PD baseline dashed.
local flat = {}
for k = 1, trials do flat[k] = base.rms_e2 end
local k_axis = {}
for k = 1, trials do k_axis[k] = k end
M.plot_norms("errors_per_trial.svg", "Error norms per trial (AILC); PD baseline dashed", rows,
  { { name = "PD RMS e2", x = k_axis, y = flat, dashed = true } })
-- The arm in 3D, its deflection ×5: the page with every kept trial, the GIF with the
-- first ghosted under the last.
local shown, seen = {}, {}
for _, k in ipairs({ 1, middle, trials }) do
  if not seen[k] then shown[#shown + 1], seen[k] = { trial = kept[k], label = "trial " .. k }, true end
end
local view = M.arm_view("arm.html", shown, "The paper's scenario, AILC trials in 3D", 5)
cosim.view(view)
view.file, view.trials = "arm.gif", { shown[1], shown[#shown] ~= shown[1] and shown[#shown] or nil }
cosim.animation(view)
print("wrote " .. cosim.output .. "/summary.csv, trial CSVs, figures, arm.html and arm.gif")
