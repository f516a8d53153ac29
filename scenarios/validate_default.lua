-- α/β validation of the default vehicle (the Scout 2.0-like scout2) for the planner's default
-- feasibility settings: edges of one planner step (0.5 m) on the paper's hills and forest and on
-- a steep generated terrain (hills with twice the relief, slopes to ~55°), each judged by the
-- planner's check on the map the LiDAR builds on the way there and driven from rest at two
-- speeds. The terrains, edges and grid are in lib/validation.lua (shared with
-- validate_suspended.lua). docs/validate.md explains the method and reports the result.
local validation = require("validation")

return validation {
  name = "validate_default",
  vehicle = "scout2",
}
