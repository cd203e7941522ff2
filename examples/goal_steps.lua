-- How coarse a communication step the learning laws of examples/goal.lua take: each
-- law on the paper's task (constant target, T = 10 s) with zero-order-hold commands at
-- steps from 0.25 to 1 ms, TRIALS trials each, in parallel workers. A trial diverges
-- when it fails, or its RMS error passes 1 rad, or its peak command 1e4 N m. Prints,
-- per law, the largest step below which every tried step is stable for trial 1 and for
-- all TRIALS trials.
--
-- cosim examples/goal_steps.lua [TRIALS] [T]        (defaults 15 and 10 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 15
local T = tonumber(arg[2]) or 10
local steps = { 2.5e-4, 5e-4, 6e-4, 7e-4, 8e-4, 9e-4, 1e-3 }
local ways = { { name = "PD baseline", learning = false, ctrl = {} } }
for _, law in ipairs(require("laws")) do ways[#ways + 1] = law end

-- A worker: one law at one step; the first trial that diverged (0: none).
if cosim.job then
  local way = ways[cosim.job.way]
  local learning = way.learning ~= false
  local sys = M.closed_loop{ T = T, h = cosim.job.h, learning = learning, ctrl = way.ctrl, decimation = 8,
    memory = learning and string.format("%s/memory_%d.csv", cosim.output, cosim.job.id) or nil }
  for k = 1, learning and trials or 1 do
    local ok, trial = pcall(function() return sys:run() end)
    if not ok then return { diverged = k } end
    local s = M.stats(trial)
    local worst = math.max(s.rms_e1, s.rms_e2, s.rms_e3)
    if worst ~= worst or worst > 1 or math.max(s.max_tau1, s.max_tau2, s.max_tau3) > 1e4 then return { diverged = k } end
  end
  return { diverged = 0 }
end

local jobs = {}
for w = 1, #ways do
  for _, h in ipairs(steps) do jobs[#jobs + 1] = { id = #jobs + 1, way = w, h = h } end
end
print(string.format("Largest stable ZOH communication step on the paper's task, %d trials of %g s", trials, T))
local results = cosim.parallel{ jobs = jobs }
print(string.format("%-20s %14s %16s   first diverging trial per step (0: none)", "law", "trial 1 (ms)",
  string.format("trial %d (ms)", trials)))
for w, way in ipairs(ways) do
  local first, all, cells, broken_first, broken_all = 0, 0, {}, false, false
  for k, job in ipairs(jobs) do
    if job.way == w then
      local d = results[k].diverged
      cells[#cells + 1] = string.format("%g ms: %d", job.h * 1e3, d)
      broken_first = broken_first or d == 1
      broken_all = broken_all or d ~= 0
      if not broken_first then first = job.h end
      if not broken_all then all = job.h end
    end
  end
  print(string.format("%-20s %14g %16s   %s", way.name, first * 1e3, way.learning == false and "-" or string.format("%g", all * 1e3),
    table.concat(cells, ", ")))
end
