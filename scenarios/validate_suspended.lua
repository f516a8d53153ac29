-- α/β validation of the scout2 with its suspension (axle = "suspended"), the vehicle the shipped
-- hills, forest and demo scripts drive: the same edges, terrains, speeds and grid as
-- validate_default.lua (rigid axles), both from lib/validation.lua, so the two results compare
-- cell by cell. docs/validate.md reports both.
local validation = require("validation")

return validation {
  name = "validate_suspended",
  vehicle = { preset = "scout2", name = "scout2_suspended", axle = "suspended" },
}
