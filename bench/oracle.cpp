// bench oracle: how long the oracle (planner/oracle.h) takes to solve a large terrain at
// the map's resolution; target: 50 x 50 m at 0.1 m, corner to corner, in <= 1 s. Also the worst
// case, a goal it cannot reach, which expands every reachable cell.

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "engine/ray_caster.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_stats.h"
#include "planner/oracle.h"
#include "scenarios/truth_grid.h"

namespace hapsim::bench {

namespace {

constexpr double kTargetS = 1.0;
// corner start and goal stand this far inside the terrain (m)
constexpr double kCornerInset = 2.0;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Result benchOracle(const OracleOptions& o) {
  // rolling ground with seeded boulders: detours, not a straight line
  engine::TerrainGenOptions gen;
  gen.kind = "boulders";
  gen.size = o.size;
  gen.amplitude = 1.0;
  gen.resolution = o.resolution;
  const engine::Terrain terrain = engine::generateTerrain(gen);
  const engine::RayCaster caster(terrain, 1);
  const engine::TerrainStats st = engine::terrainStats(terrain);
  const scenarios::Fence fence{Eigen::AlignedBox2d(st.min_xy, st.max_xy),
                               static_cast<float>(st.z_max + 1.0)};
  auto t0 = std::chrono::steady_clock::now();
  const std::shared_ptr<GridMap> truth = scenarios::sampleTruth(caster, fence, o.resolution);
  const double sample_s = secondsSince(t0);

  planner::HapParams p;
  p.slope_max = planner::slopeFromDeg(o.slope_max_deg);
  p.slope_sum_max = 3.2;
  const Eigen::Vector2d start = st.min_xy + Eigen::Vector2d::Constant(kCornerInset);
  const Eigen::Vector2d goal = st.max_xy - Eigen::Vector2d::Constant(kCornerInset);
  t0 = std::chrono::steady_clock::now();
  const planner::OraclePath path = planner::shortestFeasiblePath(*truth, start, goal, 0.5, p);
  const double solve_s = secondsSince(t0);
  // the worst case: a goal off the terrain, so every reachable cell is expanded
  t0 = std::chrono::steady_clock::now();
  const planner::OraclePath all = planner::shortestFeasiblePath(
      *truth, start, st.max_xy + Eigen::Vector2d::Constant(10.0), 0.5, p);
  const double exhaust_s = secondsSince(t0);

  const nlohmann::json j = {
      {"bench", "oracle"},
      {"terrain", "boulders " + std::to_string(static_cast<int>(o.size)) + " m, amplitude 1 m"},
      {"cells", static_cast<long long>(truth->cols()) * truth->rows()},
      {"resolution_m", o.resolution},
      {"slope_max_deg", o.slope_max_deg},
      {"sample_truth_s", sample_s},
      {"found", path.found},
      {"length_m", path.length_m},
      {"lattice_length_m", path.lattice_length_m},
      {"straight_line_m", (goal - start).norm()},
      {"expanded", path.expanded},
      {"edge_checks", path.edge_checks},
      {"solve_s", solve_s},
      {"exhaustive_expanded", all.expanded},
      {"exhaustive_s", exhaust_s},
      {"target_s", kTargetS},
      {"met", solve_s <= kTargetS},
      {"exhaustive_met", exhaust_s <= kTargetS},
  };
  return {j, ""};
}

}  // namespace hapsim::bench
