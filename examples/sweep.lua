-- A communication-step sweep of the PD baseline and the first AILC trial on the
-- paper's scenario, run in parallel: one worker per core, each with its own Lua state
-- and its own plant and controller instances. With zero-order-hold torques the
-- sampled loop goes unstable above a step of about 0.8-0.9 ms (0.7-0.8 ms for the
-- AILC law), which is why the paper scenario uses h = 0.25 ms.
--
-- cosim examples/sweep.lua [T]        (default 1 s)

local M = require("manipulator")
local T = tonumber(arg[1]) or 1

-- Peak elbow command of one trial, or "diverged" when the loop blows up.
local function peak(learning, h)
  local sys = M.closed_loop{ T = T, h = h, learning = learning, decimation = 1,
    memory = learning and string.format("%s/memory_%g.csv", cosim.output, h) or nil }
  local ok, trial = pcall(function() return sys:run() end)
  if not ok then return "diverged" end
  local p = M.stats(trial).max_tau2
  return p > 1e3 and "diverged" or string.format("%.3f", p)
end

if cosim.job then -- a worker: one step size
  return { h = cosim.job.h, pd = peak(false, cosim.job.h), ailc = peak(true, cosim.job.h) }
end

local jobs = {}
for _, h in ipairs({ 1e-4, 2.5e-4, 5e-4, 7e-4, 8e-4, 9e-4, 1e-3 }) do jobs[#jobs + 1] = { h = h } end
print(string.format("Step sweep, T = %g s, in parallel: peak elbow command (a diverging loop is marked)", T))
print(string.format("%10s %16s %16s", "h (ms)", "PD max|t02|", "AILC max|t02|"))
for _, r in ipairs(cosim.parallel{ jobs = jobs }) do
  print(string.format("%10.2f %16s %16s", r.h * 1e3, r.pd, r.ailc))
end
