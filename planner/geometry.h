#pragma once
// Small planar geometry helpers shared by the planner parts.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "core/units.h"

namespace hapsim::planner {

/// Planar robot pose: position (m, world xy) and heading (rad, from world +x, counter-clockwise).
struct Pose2 {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< position (m)
  double yaw = 0.0;                              ///< heading (rad)
};

/// Wraps an angle (rad) into (-pi, pi].
inline double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// How the 8-sector index of a failed connection is computed (Eq. 5).
enum class SectorRule : std::uint8_t {
  paper_round,  ///< k = round(angle / (2pi/8)) mod 8, sectors centred on multiples of 45 degrees
  code_ceil,    ///< authors' code: half-open (k*45, (k+1)*45] intervals, angle 0 -> 7, -180 -> none
};

/// Sector (0..7) of the direction `angle` (rad, any range) under `rule`; -1 when the rule sets no
/// bit (only code_ceil at exactly -180 degrees).
inline int sectorIndex(double angle, SectorRule rule = SectorRule::paper_round) {
  constexpr double kSector = 2.0 * kPi / 8.0;
  if (rule == SectorRule::paper_round) {
    const long k = std::lround(angle / kSector);  // rounds half away from zero
    return static_cast<int>(((k % 8) + 8) % 8);
  }
  // the code works in degrees in atan2's [-180, 180] range, intervals closed at the top:
  // map (0, 360] and take ceil(theta / 45) - 1; exactly -180 falls in no interval
  const double a = (angle < -kPi || angle > kPi) ? wrapAngle(angle) : angle;
  const double deg = radToDeg(a);
  if (deg == -180.0) return -1;
  // snap away the last-bit noise of the rad/deg round trip so 45 degrees stays on its boundary
  const double theta = std::round((deg > 0.0 ? deg : deg + 360.0) * 1e9) / 1e9;
  return static_cast<int>(std::ceil(theta / 45.0)) - 1;
}

/// Number of set bits in an 8-sector mask.
inline int sectorCount(std::uint8_t mask) {
  int n = 0;
  for (int i = 0; i < 8; ++i) n += (mask >> i) & 1;
  return n;
}

/// Records a failed connection in `sector` (0..7, negative = none) of the saturated vector and
/// returns true when at least `saturation_sectors` distinct sectors are set (Eq. 5).
inline bool recordFailure(std::uint8_t& mask, int sector, int saturation_sectors) {
  if (sector >= 0 && sector < 8) mask = static_cast<std::uint8_t>(mask | (1u << sector));
  return sectorCount(mask) >= saturation_sectors;
}

/// Shortest distance (m) from point p to segment ab.
inline double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return (a + t * ab - p).norm();
}

/// Axis-aligned box (m, world xy).
struct Box2 {
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= lo.x() && p.y() >= lo.y() && p.x() <= hi.x() && p.y() <= hi.y();
  }
  bool empty() const { return !(hi.x() > lo.x() && hi.y() > lo.y()); }
};

/// The square window of side `size` (m) centred on `centre`.
inline Box2 windowAround(const Eigen::Vector2d& centre, double size) {
  const Eigen::Vector2d half(size / 2.0, size / 2.0);
  return {centre - half, centre + half};
}

/// Intersection of two boxes (may be empty).
inline Box2 intersect(const Box2& a, const Box2& b) {
  return {a.lo.cwiseMax(b.lo), a.hi.cwiseMin(b.hi)};
}

}  // namespace hapsim::planner
