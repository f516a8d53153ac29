#pragma once
// Sensing setups the LiDAR bench and the LiDAR tests share: where a sensor stands on a terrain,
// and Bullet's reference world to check a scan against.

#include <Eigen/Geometry>

#include "engine/terrain.h"
#include "engine/world.h"

namespace hapsim::bench {

/// Height of the LiDAR above the ground under it (the default mount, m).
inline constexpr double kSensorHeightM = 0.45;

/// The xy box of the terrain's ground vertices.
Eigen::AlignedBox2d groundExtent(const engine::Terrain& terrain);
/// The point kSensorHeightM above the ground at (x, y).
Eigen::Vector3d sensorPosition(const engine::Terrain& terrain, double x, double y);
/// A sensor at `position` turned by `yaw` and tilted by `pitch`, then `roll` (rad).
Eigen::Isometry3d sensorPose(const Eigen::Vector3d& position, double yaw, double pitch,
                             double roll = 0.0);
/// Bullet's reference for a scan: the terrain in `world` as a BVH triangle mesh, Bullet's exact
/// (and fastest) ray path, obstacles as meshes.
void setMeshTerrain(engine::World& world, const engine::Terrain& terrain);

}  // namespace hapsim::bench
