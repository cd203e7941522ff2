-- The closed loop of the paper (plant RigidFlexManipulator3D, controller AILCController)
-- shared by the example scenarios: references, disturbances, the system, statistics.

local M = {}

M.fmus = (os.getenv("COSIM_FMU_DIR") or "target/fmu") .. "/"
M.target = { 0.1, 0.4, 0.0 }

-- The paper's disturbances d1..d3 (Section 4), 0.24 (0.3 sin πt) + cos 5πt and so on,
-- as cosim signals: evaluated natively each step (a Lua function would be called
-- there), and callable as M.disturbance[i](t).
local function paper_disturbance(gain, amplitude, cosine_frequency)
  return gain * cosim.sine{ amplitude = amplitude, frequency = 0.5 } + cosim.cosine{ frequency = cosine_frequency }
end
M.disturbance = { paper_disturbance(0.24, 0.3, 2.5), paper_disturbance(0.32, 0.5, 1.0), paper_disturbance(0.28, 0.3, 2.0) }

-- A quintic rise from 0 to `goal` over `rise` seconds, then hold: it starts at θ(0) = 0
-- with zero rate, so assumption A4 holds. Returns angle and rate functions of time.
function M.quintic(goal, rise)
  local function s(t) return math.min(t / rise, 1.0) end
  local angle = function(t)
    local x = s(t)
    return goal * (10 * x ^ 3 - 15 * x ^ 4 + 6 * x ^ 5)
  end
  local rate = function(t)
    if t >= rise then return 0.0 end
    local x = s(t)
    return goal * (30 * x ^ 2 - 60 * x ^ 3 + 30 * x ^ 4) / rise
  end
  return angle, rate
end

-- The closed loop. Options: T, h, learning, memory (file), disturbances (false: none,
-- d = 0), smooth (quintic reference
-- rising over `rise` s instead of the constant target), decimation, tables `plant`
-- and `ctrl` of extra parameter values, `record`, more variables to record, and
-- `plant_as`, the plant's sys:add options (say { interface = "me", solver = "bdf" })
-- with `tolerance` for a Model Exchange solver; `stations`, record the arm's positions
-- for M.arm_view (cosim.view, cosim.animation).
function M.closed_loop(o)
  local sys = cosim.system{ start = 0, stop = o.T, step = o.h or 2.5e-4, decimation = o.decimation or 4,
                            tolerance = o.tolerance }
  sys:add("plant", M.fmus .. "RigidFlexManipulator3D.fmu", o.plant_as)
  sys:add("ctrl", M.fmus .. "AILCController.fmu")
  sys:set{ ["plant.saturation"] = false, ["ctrl.learning"] = o.learning }
  if o.learning and o.memory then
    os.remove(o.memory)
    sys:set("ctrl.memory_file", o.memory)
  end
  for name, value in pairs(o.plant or {}) do sys:set("plant." .. name, value) end
  for name, value in pairs(o.ctrl or {}) do sys:set("ctrl." .. name, value) end
  for i = 1, 3 do
    sys:connect("plant.theta" .. i, "ctrl.theta" .. i)
    sys:connect("plant.dtheta" .. i, "ctrl.dtheta" .. i)
    sys:connect("ctrl.tau" .. i, "plant.tau" .. i)
    if o.smooth then
      local angle, rate = M.quintic(M.target[i], o.rise or 2.0)
      sys:input("ctrl.theta_d" .. i, angle)
      sys:input("ctrl.dtheta_d" .. i, rate)
    else
      sys:set("ctrl.theta_d" .. i, M.target[i])
    end
    if o.disturbances ~= false then sys:input("plant.d" .. i, M.disturbance[i]) end
    sys:record("plant.theta" .. i, "ctrl.e" .. i, "ctrl.tau" .. i, "plant.tau_sat" .. i)
  end
  sys:record("plant.w_tip")
  for k = 1, 10 do sys:record(string.format("plant.w_%02d", k)) end
  for _, name in ipairs(o.record or {}) do sys:record(name) end
  if o.stations then
    for _, point in ipairs(M.arm_points()) do
      for _, c in ipairs(point) do if type(c) == "string" then sys:record(c) end end
    end
  end
  return sys
end

-- The arm as a chain of points for cosim.view: the shoulder (fixed at the origin, on
-- the base axis), the elbow and the ten stations of the flexible link (the last is the
-- tip), from the plant's station outputs (docs/interface.md).
local function station(k) return string.format("%02d", k) end
function M.arm_points()
  local points = { { 0, 0, 0 }, { "plant.elbow_x", "plant.elbow_y", "plant.elbow_z" } }
  for k = 1, 10 do
    points[#points + 1] = { "plant.x_" .. station(k), "plant.y_" .. station(k), "plant.z_" .. station(k) }
  end
  return points
end

-- The stations' pose with the arm at rest at `angles`: a plant instance (with the
-- parameter values in `plant`, as closed_loop's) posed there by its initial angles,
-- read after initialization (the plant's own kinematics); and its flexible link's length.
function M.pose(angles, plant)
  local sys = cosim.system{ stop = 1, step = 1e-3 }
  sys:add("plant", M.fmus .. "RigidFlexManipulator3D.fmu")
  for name, value in pairs(plant or {}) do sys:set("plant." .. name, value) end
  for i = 1, 3 do sys:set("plant.theta" .. i .. "_0", angles[i]) end
  sys:initialize()
  local points = {}
  for k, point in ipairs(M.arm_points()) do
    points[k] = {}
    for a, c in ipairs(point) do points[k][a] = type(c) == "string" and sys:get(c) or c end
  end
  local l2 = sys:get("plant.l2")
  sys:finish()
  return points, l2
end

-- The options cosim.view and cosim.animation share for `trials` (trials or
-- { trial = t, label = "..." } tables recorded with `stations`): the arm's chain on its
-- base axis, its flexible link's deflections w_NN at NN/10 · l2, the target pose as a
-- ghost; `plant`, the parameter values the trials' plant had (closed_loop's `plant`).
function M.arm_view(file, trials, title, exaggeration, plant)
  local target, l2 = M.pose(M.target, plant)
  local arc, columns, stations = {}, {}, {}
  for k = 1, 10 do
    arc[k], columns[k], stations[k] = k / 10 * l2, "plant.w_" .. station(k), k + 2
  end
  return { file = file, title = title, points = M.arm_points(), trials = trials, exaggeration = exaggeration, axis = true,
    deflection = { root = 2, stations = stations, arc = arc, columns = columns },
    target = { label = "target θd", points = target } }
end

-- Per-trial figures: max |e_i|, RMS e_i, |e_i(T)|, max |w_tip|, max |τ0i| (before
-- saturation), max |τ̄0i| (after).
function M.stats(trial)
  local row = {}
  for i = 1, 3 do
    local e = trial:summary("ctrl.e" .. i)
    row["max_e" .. i], row["rms_e" .. i], row["final_e" .. i] = e.max_abs, e.rms, math.abs(e.final)
    row["max_tau" .. i] = trial:summary("ctrl.tau" .. i).max_abs
    row["max_tau_sat" .. i] = trial:summary("plant.tau_sat" .. i).max_abs
  end
  row.max_w_tip = trial:summary("plant.w_tip").max_abs
  return row
end

M.columns = { "max_e1", "max_e2", "max_e3", "rms_e1", "rms_e2", "rms_e3", "final_e1", "final_e2", "final_e3",
  "max_w_tip", "max_tau1", "max_tau2", "max_tau3" }

function M.print_header()
  print(string.format("%-9s %10s %10s %10s  %10s %10s %10s  %10s %10s %10s  %10s  %8s %8s %8s",
    "trial", "max|e1|", "max|e2|", "max|e3|", "rms e1", "rms e2", "rms e3", "|e1(T)|", "|e2(T)|", "|e3(T)|",
    "max|w_tip|", "max|t01|", "max|t02|", "max|t03|"))
end

function M.print_row(label, r)
  print(string.format("%-9s %10.3e %10.3e %10.3e  %10.3e %10.3e %10.3e  %10.3e %10.3e %10.3e  %10.3e  %8.3f %8.3f %8.3f",
    label, r.max_e1, r.max_e2, r.max_e3, r.rms_e1, r.rms_e2, r.rms_e3, r.final_e1, r.final_e2, r.final_e3,
    r.max_w_tip, r.max_tau1, r.max_tau2, r.max_tau3))
end

-- What each summary column is, for the Parquet file's field metadata.
M.about = { max_e = { "rad", "max |e%d| over the trial" }, rms_e = { "rad", "RMS of e%d over the trial" },
  final_e = { "rad", "|e%d(T)|" }, max_tau = { "N.m", "max |tau0%d| (the command before saturation)" } }

-- A table under the output folder, one row per labelled trial (trial 0: the PD
-- baseline): CSV, or Parquet when the name ends in .parquet.
function M.write_summary(file, labelled)
  local columns = { { name = "trial", values = {}, description = "trial number (0: PD baseline)" } }
  for _, c in ipairs(M.columns) do
    local stem, i = c:match("^(.-)(%d)$")
    local about = stem and M.about[stem]
    columns[#columns + 1] = c == "max_w_tip" and { name = c, values = {}, unit = "m", description = "max |w_tip|" }
      or { name = c, values = {}, unit = about[1], description = string.format(about[2], tonumber(i)) }
  end
  for r, entry in ipairs(labelled) do
    columns[1].values[r] = entry.label
    for k, c in ipairs(M.columns) do columns[k + 1].values[r] = entry.row[c] end
  end
  cosim.write_table(file, columns)
end

-- Error norms per trial on a log axis.
function M.plot_norms(file, title, rows, extra)
  local k_axis, norms = {}, { {}, {}, {}, {} }
  for k, r in ipairs(rows) do
    k_axis[k] = k
    for i = 1, 3 do norms[i][k] = r["rms_e" .. i] end
    norms[4][k] = r.max_w_tip
  end
  local series = { { name = "RMS e1", x = k_axis, y = norms[1] }, { name = "RMS e2", x = k_axis, y = norms[2] },
    { name = "RMS e3", x = k_axis, y = norms[3] }, { name = "max |w_tip|", x = k_axis, y = norms[4] } }
  for _, s in ipairs(extra or {}) do series[#series + 1] = s end
  cosim.plot{ file = file, title = title, xlabel = "trial", ylabel = "RMS e_i (rad), max |w_tip| (m)", log = true,
    series = series }
end

return M
