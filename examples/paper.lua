-- The paper's Section 4 scenario (shared/docs/model.md): 15 trials of the AILC law on
-- the rigid-flexible manipulator, constant target θd = (0.1, 0.4, 0) rad, the three
-- disturbances d1..d3, saturation off, θ(0) = 0, T = 10 s, h = 0.25 ms; and the PD
-- baseline the paper's "without AILC" figures use.
--
-- Prints a per-trial table and writes, under the output folder: summary.csv, the
-- trial CSVs of the baseline and of the first, a middle and the last AILC trial, and
-- the figures matching the paper's Figs 2-9 plus per-trial error norms.
--
-- cosim examples/paper.lua [TRIALS] [T]        (defaults 15 and 10 s)

local trials = tonumber(arg[1]) or 15
local T = tonumber(arg[2]) or 10
local h = 2.5e-4
local fmus = (os.getenv("COSIM_FMU_DIR") or "target/fmu") .. "/"
local target = { 0.1, 0.4, 0.0 }
local pi = math.pi
local disturbance = {
  function(t) return 0.24 * (0.3 * math.sin(pi * t)) + math.cos(5 * pi * t) end,
  function(t) return 0.32 * (0.5 * math.sin(pi * t)) + math.cos(2 * pi * t) end,
  function(t) return 0.28 * (0.3 * math.sin(pi * t)) + math.cos(4 * pi * t) end,
}
local memory = cosim.output .. "/memory.csv"
os.remove(memory)

-- Plant and controller in closed loop; the controller learns when `learning` is true.
local function closed_loop(learning)
  -- Recorded every 4th step (1 ms), which the figures and the table use.
  local sys = cosim.system{ start = 0, stop = T, step = h, decimation = 4 }
  sys:add("plant", fmus .. "RigidFlexManipulator3D.fmu")
  sys:add("ctrl", fmus .. "AILCController.fmu")
  sys:set{ ["plant.saturation"] = false, ["ctrl.learning"] = learning }
  if learning then sys:set("ctrl.memory_file", memory) end
  for i = 1, 3 do
    sys:connect("plant.theta" .. i, "ctrl.theta" .. i)
    sys:connect("plant.dtheta" .. i, "ctrl.dtheta" .. i)
    sys:connect("ctrl.tau" .. i, "plant.tau" .. i)
    sys:set("ctrl.theta_d" .. i, target[i])
    sys:input("plant.d" .. i, disturbance[i])
    sys:record("plant.theta" .. i, "ctrl.e" .. i, "ctrl.tau" .. i)
  end
  sys:record("plant.w_tip")
  for k = 1, 10 do sys:record(string.format("plant.w_%02d", k)) end
  return sys
end

local function stats(trial)
  local row = { trial = trial }
  for i = 1, 3 do
    local e = trial:summary("ctrl.e" .. i)
    row["max_e" .. i], row["rms_e" .. i], row["final_e" .. i] = e.max_abs, e.rms, math.abs(e.final)
    row["max_tau" .. i] = trial:summary("ctrl.tau" .. i).max_abs
  end
  row.max_w_tip = trial:summary("plant.w_tip").max_abs
  return row
end

local header = string.format("%-9s %10s %10s %10s  %10s %10s %10s  %10s %10s %10s  %10s  %8s %8s %8s",
  "trial", "max|e1|", "max|e2|", "max|e3|", "rms e1", "rms e2", "rms e3", "|e1(T)|", "|e2(T)|", "|e3(T)|",
  "max|w_tip|", "max|t01|", "max|t02|", "max|t03|")
local function show(label, r)
  print(string.format("%-9s %10.3e %10.3e %10.3e  %10.3e %10.3e %10.3e  %10.3e %10.3e %10.3e  %10.3e  %8.3f %8.3f %8.3f",
    label, r.max_e1, r.max_e2, r.max_e3, r.rms_e1, r.rms_e2, r.rms_e3, r.final_e1, r.final_e2, r.final_e3,
    r.max_w_tip, r.max_tau1, r.max_tau2, r.max_tau3))
end

print(string.format("Paper scenario: %d trials, T = %g s, h = %g s (output in %s)", trials, T, h, cosim.output))
print(header)
local baseline = closed_loop(false):run()
baseline:csv("baseline.csv")
local base = stats(baseline)
show("PD", base)

local ailc = closed_loop(true)
local rows, kept = {}, {}
local middle = math.max(1, (trials + 1) // 2)
for k = 1, trials do
  local trial = ailc:run()
  rows[k] = stats(trial)
  show(tostring(k), rows[k])
  if k == 1 or k == middle or k == trials then
    kept[k] = trial
    trial:csv(string.format("trial%02d.csv", k))
  end
end

-- summary.csv: one row per trial, the baseline as trial 0.
local f = assert(io.open(cosim.output .. "/summary.csv", "w"))
local columns = { "max_e1", "max_e2", "max_e3", "rms_e1", "rms_e2", "rms_e3", "final_e1", "final_e2", "final_e3",
  "max_w_tip", "max_tau1", "max_tau2", "max_tau3" }
f:write("trial," .. table.concat(columns, ",") .. "\n")
local function line(k, r)
  local v = {}
  for _, c in ipairs(columns) do v[#v + 1] = string.format("%.17g", r[c]) end
  f:write(k .. "," .. table.concat(v, ",") .. "\n")
end
line(0, base)
for k = 1, trials do line(k, rows[k]) end
f:close()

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
local k_axis, norms = {}, { {}, {}, {}, {} }
for k = 1, trials do
  k_axis[k] = k
  for i = 1, 3 do norms[i][k] = rows[k]["rms_e" .. i] end
  norms[4][k] = rows[k].max_w_tip
end
local function flat(v) local c = {} for k = 1, trials do c[k] = v end return c end
cosim.plot{ file = "errors_per_trial.svg", title = "Error norms per trial (AILC); PD baseline dashed",
  xlabel = "trial", ylabel = "RMS e_i (rad), max |w_tip| (m)", log = true,
  series = { { name = "RMS e1", x = k_axis, y = norms[1] }, { name = "RMS e2", x = k_axis, y = norms[2] },
             { name = "RMS e3", x = k_axis, y = norms[3] }, { name = "max |w_tip|", x = k_axis, y = norms[4] },
             { name = "PD RMS e2", x = k_axis, y = flat(base.rms_e2), dashed = true } } }
print("wrote " .. cosim.output .. "/summary.csv, trial CSVs and figures")
