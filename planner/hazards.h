#pragma once
// planner::HazardSet: the explicit hazard map, one bubble per saturated node, kept for the run.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "planner/spatial_hash.h"

namespace hapsim::planner {

/// A hazard bubble: a saturated node's position and the inflation radius.
struct Hazard {
  Eigen::Vector2f p = Eigen::Vector2f::Zero();  ///< centre (m)
  float radius = 0.0f;                          ///< radius (m)
};

class HazardSet {
 public:
  /// `max_radius`: the largest bubble radius that will be added (m); sets the index cell.
  explicit HazardSet(double max_radius = 1.0);

  /// Adds a bubble.
  void add(const Eigen::Vector2d& p, double radius);
  /// True if p lies strictly inside a bubble.
  bool inside(const Eigen::Vector2d& p) const;
  /// True if segment ab passes strictly inside a bubble. A bubble that contains `exempt` (e.g. the
  /// robot's root, so it can always leave) does not count when exempt_a is set and equals a.
  bool blocksSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     bool exempt_a = false) const;
  /// Distance (m) from p to the nearest bubble centre within `reach`, or +inf.
  double nearestCentre(const Eigen::Vector2d& p, double reach) const;

  const std::vector<Hazard>& all() const { return hazards_; }
  std::size_t size() const { return hazards_.size(); }
  void clear();
  std::size_t bytes() const { return hazards_.capacity() * sizeof(Hazard) + index_.bytes(); }

 private:
  double max_radius_;
  std::vector<Hazard> hazards_;
  SpatialHash index_;
};

}  // namespace hapsim::planner
