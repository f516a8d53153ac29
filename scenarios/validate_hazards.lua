-- α/β validation of the suspended scout2 (the hazard suite's vehicle, scenarios/hazards.lua) on
-- the hazard terrains: a rolling pit with vertical walls, a terrace with a ramp, a 45° knife
-- ridge with a pass, a dense boulder field, the ERC 2022 Mars yard and Verti-Bench world 5. The
-- edges, speeds and grid are validate_default.lua's (lib/validation.lua); the closed loop drives
-- the shipped demo, hills and forest at the recommendation. The approach's view fills the blind
-- zone as the closed loop does: filled round every pose, it bridges the shadows of the Mars
-- yard's channel, and edges down into it read 29° where they are 51-53°. docs/validate.md
-- reports the result.
local validation = require("validation")

return validation {
  name = "validate_hazards",
  vehicle = { preset = "scout2", name = "scout2_suspended", axle = "suspended" },
  sense = { from = 4.0, to = 1.0, step = 0.25, blind_fill_start_only = true },
  terrains = {
    { name = "pits_rolling", generate = { kind = "pits", size = 30, depth = 3, pit_size = 6, amplitude = 1.0, seed = 2 } },
    { name = "terrace_ramp", generate = { kind = "terrace", size = 30, steps = 2, step_height = 0.5, ramp_width = 5 } },
    { name = "ridge45_pass", generate = { kind = "knife_ridge", size = 30, height = 1.5, angle_deg = 45, pass_width = 3 } },
    { name = "boulders_dense", generate = { kind = "boulders", size = 30, count = 150, amplitude = 0.5, seed = 3 } },
    { name = "marsyard2022", file = "../assets/terrain/marsyard2022.tif" },
    { name = "vertibench5", file = "../assets/terrain/vertibench_5.bmp", size = { x = 64.5, y = 64.5 }, height_range = { min = 0, max = 4.8 } },
  },
}
