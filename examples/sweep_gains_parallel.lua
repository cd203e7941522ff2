-- The learning-gain sweep on one machine's threads (cosim.parallel) instead of Dask:
-- every combination of the Γ and Kd scales, each campaign in its own worker; prints the
-- last trial's RMS e2 per point. For comparison with the Dask sweep (the sweep
-- benchmark times both).
--
-- cosim examples/sweep_gains_parallel.lua TRIALS T GAMMA_SCALES KD_SCALES [WORKERS]
--   e.g. cosim examples/sweep_gains_parallel.lua 15 10 0.25,1,4 0.5,1,2 2

local G = require("gains")

if cosim.job then
  local labelled = G.campaign(cosim.job, string.format("%s/memory_%d.csv", cosim.output, cosim.job.id))
  return { id = cosim.job.id, rms_e2 = labelled[#labelled].row.rms_e2 }
end

local function numbers(text)
  local list = {}
  for v in (text or ""):gmatch("[^,]+") do list[#list + 1] = assert(tonumber(v), "not a number: " .. v) end
  return list
end
local trials, T = tonumber(arg[1]) or 15, tonumber(arg[2]) or 10
local gammas, kds = numbers(arg[3] or "0.25,1,4"), numbers(arg[4] or "0.5,1,2")
local jobs = {}
for _, g in ipairs(gammas) do
  for _, k in ipairs(kds) do
    jobs[#jobs + 1] = { id = #jobs + 1, trials = trials, T = T, gamma_scale = g, kd_scale = k }
  end
end
local results = cosim.parallel{ jobs = jobs, workers = tonumber(arg[5]) }
print(string.format("%12s %10s %14s", "gamma_scale", "kd_scale", "last RMS e2"))
for k, r in ipairs(results) do
  print(string.format("%12g %10g %14.4e", jobs[k].gamma_scale, jobs[k].kd_scale, r.rms_e2))
end
