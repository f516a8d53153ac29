// Plans across a synthetic 30 x 20 m map with a wall that has one gap, as the planner would on a
// robot: it sees only what a 5 m sensor has revealed so far. A point robot moves a step along
// each plan. Prints what happened; exit 0 when the goal is reached, 1 otherwise.

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/grid_map.h"
#include "planner/hap.h"

namespace {

using namespace hapsim::planner;
// the map and the random source come from hapsim's core
using hapsim::GridMap;
using hapsim::MapView;
using hapsim::Rng;

// The ground truth, with every cell unknown (NaN) until it has come within range of the robot.
class RevealedMap final : public MapView {
 public:
  RevealedMap(const GridMap& truth, double range_m)
      : truth_(truth), range_m_(range_m), seen_(static_cast<size_t>(truth.cols() * truth.rows())) {}

  void reveal(const Eigen::Vector2d& robot) {
    for (int iy = 0; iy < rows(); ++iy)
      for (int ix = 0; ix < cols(); ++ix)
        if ((cellCenter(ix, iy) - robot).norm() <= range_m_) seen_[index(ix, iy)] = true;
  }

  double resolution() const override { return truth_.resolution(); }
  int cols() const override { return truth_.cols(); }
  int rows() const override { return truth_.rows(); }
  Eigen::Vector2d origin() const override { return truth_.origin(); }
  float height(int ix, int iy) const override {
    if (ix < 0 || iy < 0 || ix >= cols() || iy >= rows() || !seen_[index(ix, iy)])
      return GridMap::kUnknown;
    return truth_.height(ix, iy);
  }

 private:
  size_t index(int ix, int iy) const { return static_cast<size_t>(iy * cols() + ix); }
  const GridMap& truth_;
  double range_m_;
  std::vector<bool> seen_;
};

}  // namespace

int main() {
  // gentle rolling ground at 0.1 m cells, and a 1 m wall at x = 14 m open for 3 m at y in [14, 17)
  GridMap truth(300, 200, 0.1, Eigen::Vector2d(0.0, 0.0));
  truth.fill([](const Eigen::Vector2d& p) {
    return 0.15 * std::sin(0.4 * p.x()) * std::cos(0.3 * p.y());
  });
  for (int iy = 0; iy < truth.rows(); ++iy)
    if (iy < 140 || iy >= 170)
      for (int ix = 140; ix < 143; ++ix) truth.set(ix, iy, 1.0f);
  RevealedMap map(truth, 5.0);

  Hap hap(HapParams{});  // the defaults the shipped scenarios start from
  Rng rng(7);            // one seeded source: the same seed gives the same plans
  Pose2 pose{{3.0, 6.0}, 0.0};
  const Eigen::Vector2d goal(26.0, 6.0);
  const double step_m = 0.25;  // how far the robot moves per tick

  for (int tick = 1; tick <= 1500; ++tick) {
    map.reveal(pose.xy);
    const Plan plan = hap.tick(map, pose, goal, Budget{}, rng);
    if (plan.status == PlanStatus::reached) {
      std::printf(
          "reached the goal after %d ticks at (%.2f, %.2f); tree %zu nodes, graph %zu vertices\n",
          tick, pose.xy.x(), pose.xy.y(), plan.stats.tree_nodes, plan.stats.graph_vertices);
      return 0;
    }
    if (plan.status == PlanStatus::unreachable) {
      std::printf("gave up after %d ticks at (%.2f, %.2f): %s\n", tick, pose.xy.x(), pose.xy.y(),
                  toString(plan.unreachable));
      return 1;
    }
    // a step toward the first waypoint that is not where the robot stands
    for (const Eigen::Vector3d& w : plan.path) {
      const Eigen::Vector2d d = w.head<2>() - pose.xy;
      if (d.norm() < 1e-3) continue;
      pose.yaw = std::atan2(d.y(), d.x());
      pose.xy += d.normalized() * std::min(step_m, d.norm());
      break;
    }
  }
  std::printf("did not reach the goal; robot at (%.2f, %.2f)\n", pose.xy.x(), pose.xy.y());
  return 1;
}
