-- The paper's closed loop as SSP (docs/ssp.md): the plant and the controller, the nine
-- connections and the scenario's parameters written as an .ssp that other tools open
-- (OMSimulator, fmpy, libcosim), then read back with cosim.ssp and run against the
-- same loop wired here: the first AILC trial, the disturbances at zero (SSP carries no
-- time functions), must give the same rows bit for bit.
--
-- cosim examples/ssp.lua [T]        (default 10 s; writes paper_loop.ssp)

local M = require("manipulator")
local T = tonumber(arg[1]) or 10
local h = 2.5e-4

local wired = M.closed_loop{ T = T, h = h, learning = true, disturbances = false, decimation = 1 }
local file = wired:export_ssp("paper_loop.ssp")
print("wrote " .. file)

local names = {}
for i = 1, 3 do
  names[#names + 1] = "plant.theta" .. i
  names[#names + 1] = "ctrl.tau" .. i
  names[#names + 1] = "ctrl.e" .. i
end
names[#names + 1] = "plant.w_tip"
local read = cosim.ssp(file, { record = names })
local a, b = wired:run(), read:run()
local rows = #a:column("time")
assert(#b:column("time") == rows, string.format("%d rows wired, %d from the SSP", rows, #b:column("time")))
for _, name in ipairs(names) do
  local x, y = a:column(name), b:column(name)
  for j = 1, rows do
    if x[j] ~= y[j] then
      error(string.format("%s differs at row %d: %.17g wired, %.17g from the SSP", name, j, x[j], y[j]))
    end
  end
end
print(string.format("the SSP's trial equals the wired loop's: %d rows x %d columns, bit for bit", rows, #names))
