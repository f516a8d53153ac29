#include "scenarios/drive_session.h"

#include <algorithm>
#include <cmath>

#include "scenarios/sensing.h"

namespace hapsim::scenarios {

DriveSession::DriveSession(const engine::Terrain& terrain, const engine::VehicleDef& vehicle,
                           const engine::StartPose& start, const planner::FollowerParams& follower,
                           const engine::WorldDef& world, const engine::MonitorDef& monitor,
                           double follower_period)
    : DriveSession(terrain, vehicle, engine::placeOnGround(terrain, vehicle, start), follower,
                   world, monitor, follower_period) {}

DriveSession::DriveSession(const engine::Terrain& terrain, const engine::VehicleDef& vehicle,
                           const Eigen::Isometry3d& base, const planner::FollowerParams& follower,
                           const engine::WorldDef& world, const engine::MonitorDef& monitor,
                           double follower_period)
    : sim_(terrain, vehicle, base, world, engine::TerrainCollisionOptions{}, monitor),
      follower_(follower),
      follower_period_(follower_period) {
  follower_.setTipGeometry(tipGeometry(vehicle));
}

void DriveSession::settle(double seconds, const std::function<bool()>& stop) {
  sim_.vehicle().brake();
  const long steps = std::lround(seconds / dt());
  for (long i = 0; i < steps; ++i) {
    sim_.step();
    if (stop && stop()) break;
  }
  start_t_ = next_follow_ = sim_.time();
}

void DriveSession::follow(const std::vector<Eigen::Vector3d>& path, const MapView* view) {
  // the follower's acceleration limit works from the speed being commanded, not the measured
  // one: on a slope the vehicle lags its command, and limiting against the measured speed would
  // keep the command from ever growing
  const Eigen::Vector3d up = upInBody(sim_.vehicle().basePose());
  const planner::Command c =
      follower_.command(path, pose(), sim_.vehicle().applied().v, follower_period_, view, &up);
  sim_.vehicle().setCommand({c.v, c.omega});
  next_follow_ += follower_period_;
}

long DriveSession::stepsEvery(double period) const {
  return std::max(1L, std::lround(period / dt()));
}

planner::Pose2 DriveSession::pose() const {
  const engine::VehicleSample& s = sim_.monitor().last();
  return {s.position.head<2>(), s.yaw};
}

}  // namespace hapsim::scenarios
