-- A task that computes for `seconds` of CPU time, then writes its summary: long enough
-- for a test to kill its worker in the middle. Param `seconds` must be a number.
local p = cosim.params
-- Text without a newline: cosim's own last line still says how the task ended.
io.write("busy ")
local started = os.clock()
local count = 0
while os.clock() - started < p.seconds do count = count + 1 end
cosim.write_table("summary.parquet", { { name = "id", values = { p.id } }, { name = "seconds", values = { p.seconds } } })
