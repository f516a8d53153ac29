#include "apps/hapsim/json_io.h"

namespace hapsim::cli {

nlohmann::json toJson(const engine::VehicleDef& d) {
  return {
      {"name", d.name},
      {"mass", d.mass},
      {"wheel_mass", d.wheel_mass},
      {"length", d.length},
      {"width", d.width},
      {"height", d.height},
      {"ground_clearance", d.ground_clearance},
      {"com_height", d.com_height},
      {"com_x", d.com_x},
      {"wheelbase", d.wheelbase},
      {"track", d.track},
      {"wheel_radius", d.wheel_radius},
      {"wheel_width", d.wheel_width},
      {"wheel_shape", d.wheel_shape == engine::WheelShape::kSphere ? "sphere" : "cylinder"},
      {"axle", d.axle == engine::Axle::kSuspended ? "suspended" : "rigid"},
      {"suspension_travel", d.suspension_travel},
      {"suspension_stiffness", d.suspension_stiffness},
      {"suspension_damping", d.suspension_damping},
      {"wheel_friction", d.wheel_friction},
      {"motor_torque_max", d.motor_torque_max},
      {"speed_max", d.speed_max},
      {"yaw_rate_max", d.yaw_rate_max},
      {"accel_max", d.accel_max},
      {"yaw_accel_max", d.yaw_accel_max},
  };
}

}  // namespace hapsim::cli
