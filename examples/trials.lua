-- The paper's campaign (examples/paper.lua) without files: the AILC trials only, each
-- recorded and summarized in memory, printing the per-trial table. The benchmark
-- times the master with it against loops that make the same FMI calls.
--
-- cosim examples/trials.lua [TRIALS] [T]        (defaults 15 and 10 s)

local M = require("manipulator")
local trials = tonumber(arg[1]) or 15
local T = tonumber(arg[2]) or 10

local ailc = M.closed_loop{ T = T, h = 2.5e-4, learning = true, memory = cosim.output .. "/memory.csv" }
M.print_header()
for k = 1, trials do
  M.print_row(tostring(k), M.stats(ailc:run()))
end
