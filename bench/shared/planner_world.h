#pragma once
// The planner's synthetic worlds without the engine: a ground-truth height grid, the
// robot-centred window that reveals it around the robot, and the scripted weave drive along the
// rolling hills that `hapsim bench planner` times and the planner's memory test replays.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/grid_map.h"
#include "core/map_view.h"
#include "planner/geometry.h"

namespace hapsim::bench {

/// Ground truth for one world: heights (NaN = never observable), start, goal, and the cells the
/// robot must never stand on (walls, holes).
struct World {
  std::string name;
  GridMap truth;
  std::vector<std::uint8_t> blocked;  ///< per truth cell, 1 = wall or hole
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  double start_yaw = 0.0;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();

  /// Flat ground at z = 0, `cols` x `rows` cells of `res` m from the origin.
  World(std::string n, int cols, int rows, double res);
  /// True if p (m) lies on a blocked cell.
  bool isBlocked(const Eigen::Vector2d& p) const;
  /// Marks the cells of the box [lo, hi] (m) blocked with height h (NaN for a hole).
  void block(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, float h);
  /// Walls the edge in, thicker than the ∇ circle, so that it is a known obstacle rather than an
  /// endless frontier.
  void fence();
};

/// Cell size (m) and wall height (m) of the hand-made worlds.
inline constexpr double kWorldRes = 0.1;
inline constexpr float kWallHeight = 1.0f;

/// Rolling hills with rocks, `length` m long and 16 m wide: the scripted drive's world.
World hillsWorld(double length);

/// A robot-centred window over a World, showing only cells that have come within the sensor
/// radius of the robot (no occlusion). Implements MapView like the engine's elevation map.
class RevealingMap final : public MapView {
 public:
  RevealingMap(const World& world, double window_m, double sensor_radius);
  /// Moves the window to the robot (cell-aligned) and reveals the cells around it.
  void update(const Eigen::Vector2d& robot);

  double resolution() const override { return res_; }
  int cols() const override { return n_; }
  int rows() const override { return n_; }
  Eigen::Vector2d origin() const override { return origin_; }
  float height(int ix, int iy) const override;

 private:
  const World* world_;
  double res_;
  int n_;
  double sensor_radius_;
  int off_x_ = 0, off_y_ = 0;  // truth index of window cell (0, 0)
  Eigen::Vector2d origin_;
  std::vector<std::uint8_t> seen_;  // per truth cell
};

/// The scripted drive: 1 m/s along x from the world's start with a gentle weave in y, a planner
/// tick every 0.1 s, after standing ticks that fill the first window. Scripted rather than
/// planner-driven, so that every planner mode sees the same poses and maps.
struct WeaveDrive {
  static constexpr double kSpeed = 1.0;         ///< m/s
  static constexpr double kTickS = 0.1;         ///< s
  static constexpr double kWeaveAmp = 1.5;      ///< m
  static constexpr double kWeaveLength = 4.0;   ///< m per radian
  static constexpr double kSensorRadius = 6.0;  ///< m: about half the 12 m window, like the LiDAR
  static constexpr int kWarmupTicks = 30;       ///< standing ticks before the drive

  /// Moving ticks over `length` m.
  static int ticks(double length);
  /// Distance driven (m) at tick t (negative t: the standing ticks).
  static double distanceAt(int t);
  /// The pose `s` m along the drive, heading along the weave.
  static planner::Pose2 poseAt(const World& world, double s);
};

}  // namespace hapsim::bench
