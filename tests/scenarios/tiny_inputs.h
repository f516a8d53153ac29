#pragma once
// Small inputs the CLI tests of sweep, benchmark, validate and the cluster modes share, and the
// one way they read a file back.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hapsim::test {

/// The whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A 12 m flat world with a 4 m drive east and a 20 s limit: each run takes a second or two.
inline void writeFlatScenario(const std::filesystem::path& file) {
  std::ofstream(file) << R"(
return {
  terrain = { generate = { kind = "flat", size = 12 } },
  start = { x = -2, y = 0 }, goal = { x = 2, y = 0 },
  limits = { sim_time_s = 20 },
}
)";
}

/// The smallest validation: a flat plate (every edge traversable) and a 50° plate (no edge is:
/// the vehicle slides off, μ = 1 gives 45°, and cannot climb it), ten edges of 0.5 m driven at
/// one speed, a 2 x 2 grid; the tilt rigs on unless `rigs` is false.
inline std::string tinyValidateScript(bool rigs = true) {
  std::string s = R"(return {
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
)";
  if (!rigs) s.replace(s.find("max_false_accept"), 0, "rigs = false,\n  ");
  return s;
}

}  // namespace hapsim::test
