#pragma once
// RayCaster: first-hit ray queries against a terrain's static geometry (ground + obstacles).
//
// Built once per terrain on Embree 3 with RTC_SCENE_FLAG_ROBUST: the default triangle test lets
// rays that run exactly along shared edges slip through (lidar-measurements.md, pitfall 3). It
// holds world-frame copies of the ground and of every obstacle at its pose, nothing else: a
// vehicle is never in it, so a sensor on the vehicle cannot see itself. Two scenes: obstacles
// first (few triangles; a hit shortens the ray), then the ground; one shared BVH would stretch the
// ground's flat boxes around every tall trunk. Embree's own threads are off, so the build and the
// answers are the same on every run; castFan may be called from several threads at once.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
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
};

class RayCaster {
 public:
  /// Builds the acceleration structure (about 0.1 s for a 320k-triangle terrain). The terrain may
  /// be destroyed afterwards. castFan() splits its rays over `threads` threads (1 = the caller's
  /// only); the answers do not depend on it.
  explicit RayCaster(const Terrain& terrain, int threads = 1);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// First surface along origin + t * dir for t in [0, max_range] (dir unit length, world frame).
  RayHit cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float max_range) const;

  /// n rays from one origin: dirs[i] (unit, world frame) into hits[i]. Same answers as cast().
  /// Rays go in packets of kPacket consecutive entries, so order them so neighbours are nearly
  /// parallel. `obstacle_min_range` (optional, one per ray) is a promise: ray i meets no obstacle
  /// closer than this (m; +inf: none at all), e.g. from a conservative test against
  /// obstacleBoxes(). The obstacle pass is skipped for packets it rules out.
  void castFan(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int n, float max_range,
               RayHit* hits, const float* obstacle_min_range = nullptr) const;

  /// World-frame bounding box of each obstacle (m), in Terrain order.
  const std::vector<Eigen::AlignedBox3d>& obstacleBoxes() const { return boxes_; }
  /// Threads castFan() uses (>= 1).
  int threads() const { return threads_; }
  void setThreads(int threads);
  /// Triangles in the scene (ground and obstacles).
  int64_t triangles() const { return triangles_; }

  /// Rays traced together (see castFan).
  static constexpr int kPacket = 8;

 private:
  struct Impl;  // Embree device and scene
  std::unique_ptr<Impl> impl_;
  std::vector<Eigen::AlignedBox3d> boxes_;
  int64_t triangles_ = 0;
  int threads_ = 1;

  void castPackets(const Eigen::Vector3f& origin, const Eigen::Vector3f* dirs, int begin, int end,
                   float max_range, RayHit* hits, const float* obstacle_min_range) const;
};

}  // namespace hapsim::engine
