-- expect: unknown key 'scenario.terrian' (did you mean 'terrain'?)
return { terrian = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 }, goal = { x = 3, y = 0 } }
