-- Two short rendered demo runs: the sweep's per-run report pages (tests/browser/check.sh).
return {
  name = "tiny",
  runs = {
    { scenario = "../../scenarios/demo.lua", label = "demo", set = { ["limits.sim_time_s"] = 8 },
      seeds = { 1, 2 } },
  },
}
