-- The smallest validation that fills validation.html: a flat plate and a 50° plate, ten edges
-- driven at one speed, a 2 x 2 grid (tests/browser/check.sh).
return {
  name = "tiny", seed = 7,
  terrains = {
    { name = "flat", generate = { kind = "flat", size = 10 } },
    { name = "plate50", generate = { kind = "tilt_table", size = 10, angle_deg = 50 } },
  },
  edges = { count = 10, headings = 2, speeds = { 0.5 }, slope_bins_deg = { 0, 5, 60 },
            roughness_bins = { 0, 1 }, margin = 1.5 },
  sense = { from = 2, to = 1, step = 0.5 },
  grid = { slope_max_deg = { 15, 60 }, slope_sum_max = { 2.4, 100 } },
  max_false_accept = 0.7,
}
