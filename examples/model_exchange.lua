-- The paper's first AILC trial with the plant as Model Exchange: cosim integrates the
-- plant's 30 states with its BDF solver between the controller's samples, at the
-- given relative tolerance, and the trial is compared with the same trial with the
-- plant as Co-Simulation (its own Gauss-Legendre integrator at its defaults).
--
-- cosim examples/model_exchange.lua [TOLERANCE] [T]     (defaults 1e-8 and 10 s)

local M = require("manipulator")
local tolerance = tonumber(arg[1]) or 1e-8
local T = tonumber(arg[2]) or 10

local function trial(plant_as)
  local sys = M.closed_loop{ T = T, learning = true, memory = cosim.output .. "/memory.csv", decimation = 1,
                             plant_as = plant_as, tolerance = tolerance }
  local started = os.clock()
  local run = sys:run()
  return run, os.clock() - started
end

local me, me_seconds = trial({ interface = "me", solver = "bdf" })
local cs, cs_seconds = trial(nil)
me:csv("model_exchange.csv")
cs:csv("co_simulation.csv")
local worst = { angle = 0, w_tip = 0 }
for i = 1, 3 do
  local a, b = me:column("plant.theta" .. i), cs:column("plant.theta" .. i)
  for k = 1, #a do worst.angle = math.max(worst.angle, math.abs(a[k] - b[k])) end
end
local a, b = me:column("plant.w_tip"), cs:column("plant.w_tip")
for k = 1, #a do worst.w_tip = math.max(worst.w_tip, math.abs(a[k] - b[k])) end
print(string.format("T = %g s, BDF at rtol %g: %.2f s CPU (Co-Simulation plant: %.2f s)", T, tolerance, me_seconds, cs_seconds))
print(string.format("largest differences from the Co-Simulation trial: angles %.2e rad, tip deflection %.2e m",
  worst.angle, worst.w_tip))
