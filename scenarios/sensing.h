#pragma once
// Sensing: how the closed loop turns one LiDAR scan into the planner's view of the terrain
// (docs/sensing.md). The runner and `hapsim validate` both build the view through this class, so
// the edges validation judges are judged on the map the planner would have had.
//
//   scan (clipped to the map's half diagonal) -> ElevationMap (moved with the robot)
//   + the ground under the robot's footprint (proprioception: the LiDAR's blind zone)
//   -> the planner's view: ring gaps filled, blind zone interpolated up to the operating area
//
// The view is what the sensors and the vehicle know: the operating area's fence is no part of it
// (the planners and the follower apply it themselves, planner/operating_area.h).

#include <Eigen/Geometry>
#include <vector>

#include "core/grid_map.h"
#include "core/rng.h"
#include "engine/elevation_map.h"
#include "engine/lidar.h"
#include "engine/map_fill.h"
#include "engine/ray_caster.h"
#include "engine/terrain.h"
#include "engine/vehicle_def.h"
#include "planner/follower.h"
#include "planner/operating_area.h"

namespace hapsim::scenarios {

/// A terrain's operating area, and the wall the planners read beyond it.
struct Fence {
  Eigen::AlignedBox2d area;  // world xy (m)
  float wall_z = 0;          // height of the wall (m)
};

/// The fence of a terrain: its extent inset by about half a vehicle length, the wall well above
/// its highest point.
Fence terrainFence(const engine::Terrain& terrain);

/// The fence as the planners and the follower take it (setOperatingArea).
planner::OperatingArea operatingArea(const Fence& fence);

/// The vehicle's tip geometry (its support edges and centre of mass), for the follower's
/// energy-stability speed.
planner::TipGeometry tipGeometry(const engine::VehicleDef& vehicle);

/// The world's up direction in the frame of a body at `pose` (what an IMU at rest reads).
Eigen::Vector3d upInBody(const Eigen::Isometry3d& pose);

class Sensing {
 public:
  /// An empty elevation map centred on `center` (world xy, m); `explored_box` as ElevationMap's
  /// (an empty box: no explored mask).
  Sensing(const engine::LidarDef& lidar, const engine::ElevationMapDef& map,
          const engine::VehicleDef& vehicle, const Eigen::AlignedBox2d& area,
          const Eigen::Vector2d& center,
          const Eigen::AlignedBox2d& explored_box = Eigen::AlignedBox2d());

  /// One scan from the vehicle's base pose `base` (world) through `caster`, fused into the
  /// elevation map; then the planner's view into `out`. Noise and dropout draw from `rng`.
  void sense(const engine::RayCaster& caster, const Eigen::Isometry3d& base, Rng* rng,
             GridMap& out);
  /// sense() in its two halves, for callers that time them apart: the LiDAR scan ...
  void scan(const engine::RayCaster& caster, const Eigen::Isometry3d& base, Rng* rng);
  /// ... and the map update from the last scan, then the planner's view into `out`.
  void update(const Eigen::Isometry3d& base, GridMap& out);

  const engine::ElevationMap& map() const { return map_; }

 private:
  engine::ElevationMapDef map_def_;
  engine::VehicleDef vehicle_;
  engine::Lidar lidar_;
  engine::LidarScan scan_;
  std::vector<float> free_under_;       // per return: free space the scan saw over it (scratch)
  std::vector<Eigen::Vector3f> patch_;  // proprioceptive ground points (scratch)
  engine::ElevationMap map_;
  Eigen::AlignedBox2d area_;  // the operating area (the blind-zone fill stops at it)
  engine::BlindZone blind_;
  engine::BlindHistory blind_history_;  // the poses so far, for the blind zone's fill
  engine::GapRule gap_rule_;
  Eigen::Isometry3d lidar_mount_;  // in the vehicle's base frame
};

}  // namespace hapsim::scenarios
