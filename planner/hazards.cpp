#include "planner/hazards.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "planner/geometry.h"

namespace hapsim::planner {

HazardSet::HazardSet(double max_radius)
    : max_radius_(max_radius), index_(std::max(0.25, 2.0 * max_radius)) {}

void HazardSet::add(const Eigen::Vector2d& p, double radius) {
  max_radius_ = std::max(max_radius_, radius);
  const auto id = static_cast<std::uint32_t>(hazards_.size());
  hazards_.push_back({p.cast<float>(), static_cast<float>(radius)});
  index_.insert(id, p.cast<float>());
}

void HazardSet::clear() {
  hazards_.clear();
  index_.clear();
}

bool HazardSet::inside(const Eigen::Vector2d& p) const {
  bool hit = false;
  index_.forEachWithin(p, max_radius_, [&](std::uint32_t id, double d2) {
    const double r = hazards_[id].radius;
    hit = hit || d2 < r * r;
  });
  return hit;
}

bool HazardSet::blocksSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              bool exempt_a) const {
  const Eigen::Vector2d mid = 0.5 * (a + b);
  const double reach = 0.5 * (b - a).norm() + max_radius_;
  bool hit = false;
  index_.forEachWithin(mid, reach, [&](std::uint32_t id, double) {
    if (hit) return;
    const Eigen::Vector2d c = hazards_[id].p.cast<double>();
    const double r = hazards_[id].radius;
    if (exempt_a && (a - c).norm() < r) return;
    hit = pointSegmentDistance(c, a, b) < r;
  });
  return hit;
}

double HazardSet::nearestCentre(const Eigen::Vector2d& p, double reach) const {
  double best2 = std::numeric_limits<double>::infinity();
  index_.forEachWithin(p, reach, [&](std::uint32_t, double d2) { best2 = std::min(best2, d2); });
  return std::sqrt(best2);
}

}  // namespace hapsim::planner
