#pragma once
// RayCaster: first-hit ray queries against a terrain's static geometry (ground + obstacles).
//
// Built once per terrain on Embree 3 with RTC_SCENE_FLAG_ROBUST: the default triangle test lets
// rays that run exactly along shared edges slip through (lidar-measurements.md, pitfall 3). It
// holds world-frame copies of the ground and of every obstacle at its pose, nothing else: a
// vehicle is never in it, so a sensor on the vehicle cannot see itself. The ground is one scene,
// traced in coherent packets of 8; each obstacle is apart from it (tall trunks in the ground's
// BVH would stretch its flat boxes) and tried only with the rays a caller says can meet it: a
// convex obstacle (a trunk, a rock, a box) through its face planes (ConvexSolid), any other
// through an Embree scene of its own. Obstacles go first, so their hits end rays before the
// ground's BVH walk. Embree's own threads are off, so the build and the answers are the same on
// every run; the cast functions may be called from several threads at once. Embree finds which
// triangle a ray meets; the range is computed here in double (ray_caster.cpp), so it is the same
// on every CPU and under every Embree ISA (docs/determinism.md).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/terrain.h"

namespace hapsim::engine {

/// What a ray hit: kNoTarget, kGroundTarget, or obstacle index + kFirstObstacleTarget.
inline constexpr int16_t kNoTarget = -1;
inline constexpr int16_t kGroundTarget = 0;
inline constexpr int16_t kFirstObstacleTarget = 1;

/// One ray's answer: distance along the unit direction (m, +inf on a miss) and what it hit.
struct RayHit {
  float range = 0;
  int16_t target = kNoTarget;
  /// No hit yet: +inf, no target.
  static RayHit miss() { return {std::numeric_limits<float>::infinity(), kNoTarget}; }
};

/// The Embree ISA every RayCaster uses: "sse2", or HAPSIM_EMBREE_ISA's value ("sse4.2", "avx",
/// "avx2", "avx512"), which the determinism test sets to show the ranges do not depend on it.
std::string embreeIsa();
/// Embree's version, "3.13.5".
std::string embreeVersion();

class RayCaster {
 public:
  /// Builds the acceleration structures (about 0.1 s for a 320k-triangle terrain). The terrain
  /// may be destroyed afterwards. castFan() and castGround() split their rays over `threads`
  /// threads (1 = the caller's only); the answers do not depend on it.
  explicit RayCaster(const Terrain& terrain, int threads = 1);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// First surface along origin + t * dir for t in [0, max_range] (dir unit length, world frame).
  RayHit cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float max_range) const;

  /// n rays from one origin: dirs[i] (unit, world frame) into hits[i], ground and obstacles.
  /// Same answers as cast(). Rays go in packets of kPacket consecutive entries, so order them so
  /// neighbours are nearly parallel.
  void castFan(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int n, float max_range,
               RayHit* hits) const;

  /// The ground only, for rays 0..n: a ground hit nearer than hits[r] (and than max_range)
  /// replaces it; fill hits with misses (RayHit::miss()) to start. Run after the obstacles,
  /// whose hits end the rays early and so shorten the walk through the ground's BVH.
  void castGround(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int n,
                  float max_range, RayHit* hits) const;
  /// Obstacle `index` only, for the rays listed in rays[0..count) (indices into dirs and hits):
  /// a hit nearer than hits[r] (and than max_range) replaces it. This for every obstacle a ray
  /// may meet, then castGround(), gives castFan()'s answers; a caller that knows which rays can
  /// meet which obstacle (the Lidar does, from obstacleBoxes()) skips the rest. Convex obstacles
  /// are tested against their face planes (ConvexSolid), the others with Embree.
  void castObstacle(int index, const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs,
                    const int* rays, int count, float max_range, RayHit* hits) const;

  /// World-frame bounding box of each obstacle (m), in Terrain order.
  const std::vector<Eigen::AlignedBox3d>& obstacleBoxes() const { return boxes_; }
  /// Threads castFan() and castGround() use (>= 1).
  int threads() const { return threads_; }
  void setThreads(int threads);
  /// Triangles in the scene (ground and obstacles).
  int64_t triangles() const { return triangles_; }

  /// Rays traced together.
  static constexpr int kPacket = 8;

 private:
  struct Impl;  // Embree device and scenes
  std::unique_ptr<Impl> impl_;
  std::vector<Eigen::AlignedBox3d> boxes_;
  int64_t triangles_ = 0;
  int threads_ = 1;
};

}  // namespace hapsim::engine
