-- The learning laws that examples/goal.lua and goal_steps.lua compare on the paper's
-- task, as controller parameter tables (see the controller's documentation):
-- the paper's law; reference shaping over 2 s; shaping with the Q-filter at 20 Hz;
-- PD-type learning with γp = 300 N m/rad on every joint; PD-type with the Q-filter.

local pd_type = { gamma_p1 = 300, gamma_p2 = 300, gamma_p3 = 300 }
local function with(base, extra)
  local t = {}
  for k, v in pairs(base) do t[k] = v end
  for k, v in pairs(extra) do t[k] = v end
  return t
end

return {
  { name = "paper law", ctrl = {} },
  { name = "shaping", ctrl = { reference_rise_time = 2 } },
  { name = "shaping + Q-filter", ctrl = { reference_rise_time = 2, q_filter_cutoff = 20 } },
  { name = "PD-type", ctrl = pd_type },
  { name = "PD-type + Q-filter", ctrl = with(pd_type, { q_filter_cutoff = 20 }) },
}
