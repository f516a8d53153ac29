#include "scenarios/truth_grid.h"

#include <cmath>

#include "planner/oracle.h"

namespace hapsim::scenarios {

namespace {
// rays start this far above the fence wall, which is above the terrain (m)
constexpr double kRayStartAbove = 10.0;
// offsets (m) from a cell centre of the rays tried for its height, in order
const Eigen::Vector2f kNudges[] = {
    {0.0f, 0.0f}, {1e-3f, 3e-4f}, {-7e-4f, 1.1e-3f}, {4e-4f, -9e-4f}};
}  // namespace

std::shared_ptr<GridMap> sampleTruth(const engine::RayCaster& caster, const Fence& fence,
                                     double resolution) {
  const Eigen::Vector2d lo = fence.area.min(), hi = fence.area.max();
  const Eigen::Vector2d origin(std::floor(lo.x() / resolution) * resolution,
                               std::floor(lo.y() / resolution) * resolution);
  const int cols = static_cast<int>(std::ceil((hi.x() - origin.x()) / resolution));
  const int rows = static_cast<int>(std::ceil((hi.y() - origin.y()) / resolution));
  auto grid = std::make_shared<GridMap>(cols, rows, resolution, origin);
  const float top = static_cast<float>(fence.wall_z + kRayStartAbove);
  const float range = static_cast<float>(2.0 * (fence.wall_z + kRayStartAbove) + 1e4);
  const Eigen::Vector3f down(0.0f, 0.0f, -1.0f);
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) {
      const Eigen::Vector2d c = grid->cellCenter(ix, iy);
      if (!fence.area.contains(c)) continue;  // stays NaN
      // a vertical ray down a grid terrain's triangle edge can slip through it: then the
      // nearby points of kNudges are tried in turn
      for (const Eigen::Vector2f& d : kNudges) {
        const Eigen::Vector3f o(static_cast<float>(c.x()) + d.x(),
                                static_cast<float>(c.y()) + d.y(), top);
        const engine::RayHit hit = caster.cast(o, down, range);
        if (hit.target == engine::kNoTarget || !std::isfinite(hit.range)) continue;
        grid->set(ix, iy, top - hit.range);
        break;
      }
    }
  return grid;
}

OracleLength oracleLength(const GridMap& truth, const Eigen::Vector2d& start,
                          const std::vector<Eigen::Vector2d>& goals, double goal_tolerance,
                          const planner::HapParams& params) {
  OracleLength out;
  Eigen::Vector2d from = start;
  for (const Eigen::Vector2d& g : goals) {
    const planner::OraclePath leg =
        planner::shortestFeasiblePath(truth, from, g, goal_tolerance, params);
    if (!leg.found) return {false, 0.0};
    out.length_m += leg.length_m;
    from = leg.waypoints.back();
  }
  out.found = true;
  return out;
}

}  // namespace hapsim::scenarios
