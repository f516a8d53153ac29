-- expect: terrain is required
return {
  start = { x = 0, y = 0 }, goal = { x = 5, y = 5 },
}
