-- expect: bad_wheel_contact.lua:4: scenario.vehicle.wheel_contact = "exact": expected one of gjk, analytic
return {
  terrain = { generate = { kind = "flat", size = 20 } },
  vehicle = { preset = "scout2", wheel_contact = "exact" },
  start = { x = 8, y = 0 }, goal = { x = -8, y = 0 },
}
