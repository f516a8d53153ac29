-- expect: scenario.name = "..": expected a non-empty file name other than . and ..
-- With the default --out the name is the run folder runs/<name>: ".." would write over runs/'s parent.
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 },
  limits = { sim_time_s = 1 }, name = ".." }
