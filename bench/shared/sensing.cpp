#include "bench/shared/sensing.h"

#include "engine/terrain_shape.h"

namespace hapsim::bench {

Eigen::AlignedBox2d groundExtent(const engine::Terrain& terrain) {
  Eigen::AlignedBox2d box;
  for (const auto& v : terrain.ground.vertices) box.extend(v.head<2>().cast<double>());
  return box;
}

Eigen::Vector3d sensorPosition(const engine::Terrain& terrain, double x, double y) {
  return {x, y, engine::groundHeight(terrain, x, y) + kSensorHeightM};
}

Eigen::Isometry3d sensorPose(const Eigen::Vector3d& position, double yaw, double pitch,
                             double roll) {
  return Eigen::Translation3d(position) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

void setMeshTerrain(engine::World& world, const engine::Terrain& terrain) {
  engine::TerrainCollisionOptions col;
  col.force_mesh = true;
  world.setTerrain(terrain, col);
}

}  // namespace hapsim::bench
