-- expect: scenario.goals = <table>: expected a list {{x = .., y = ..}, ...} with no holes
return { terrain = { generate = { kind = "flat", size = 20 } },
  start = { x = 0, y = 0 },
  goals = { { x = 1, y = 0 }, nil, { x = 2, y = 0 } },
}
