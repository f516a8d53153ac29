-- expect: tilts 58.0 deg sideways (it tips from
-- A start across a 58 degree side slope: the vehicle would tip over while it settles.
return {
  name = "start_cannot_stand",
  terrain = { generate = { kind = "tilt_table", angle_deg = 58, size = 10 } },
  start = { x = 0, y = 0, yaw = 0 },
  goal = { x = 3, y = 0 },
}
