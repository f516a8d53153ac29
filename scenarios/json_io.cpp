#include "scenarios/json_io.h"

#include <cmath>

#include "core/units.h"

namespace hapsim::scenarios {

nlohmann::json toJson(const engine::VehicleDef& d) {
  nlohmann::json j = {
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
  };
  if (d.wheel_contact)  // left out when the world's is used, as before the key existed
    j["wheel_contact"] = engine::toString(*d.wheel_contact);
  return j;
}

nlohmann::json toJson(const engine::LidarDef& d) {
  return {{"beams", d.beams},
          {"vertical_min_deg", d.vertical_min_deg},
          {"vertical_max_deg", d.vertical_max_deg},
          {"vertical_deg", d.vertical_deg},
          {"azimuth_steps", d.azimuth_steps},
          {"rate_hz", d.rate_hz},
          {"range_min", d.range_min},
          {"range_max", d.range_max},
          {"mount_x", d.mount.translation().x()},
          {"mount_height", d.mount.translation().z()},
          {"range_noise_sigma", d.range_noise_sigma},
          {"dropout", d.dropout}};
}

nlohmann::json toJson(const engine::ElevationMapDef& d) {
  return {{"width", d.width},
          {"height", d.height},
          {"resolution", d.resolution},
          {"fusion_gate", d.fusion_gate},
          {"max_count", d.max_count},
          {"overhang_clearance", std::isfinite(d.overhang_clearance)
                                     ? nlohmann::json(d.overhang_clearance)
                                     : nlohmann::json("inf")},
          {"overhang_window", d.overhang_window},
          {"overhang_rays", d.overhang_rays},
          {"blind_fill_start_only", d.blind_fill_start_only}};
}

namespace {

// the rows of `table` that result.json carries, by their Lua names
template <class P>
nlohmann::json fieldsToJson(const std::vector<planner::ParamField<P>>& table, const P& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const planner::ParamField<P>& f : table) {
    if (f.flags & planner::kFieldNotInJson) continue;
    switch (f.kind) {
      case planner::FieldKind::number:
        // JSON has no infinity: slope_sum_max = inf is written as the string "inf", as Lua
        // accepts it
        j[f.name] = (f.flags & planner::kFieldInfString) && std::isinf(p.*f.number)
                        ? nlohmann::json("inf")
                        : nlohmann::json(p.*f.number);
        break;
      case planner::FieldKind::integer:
        j[f.name] = p.*f.integer;
        break;
      case planner::FieldKind::boolean:
        j[f.name] = p.*f.boolean;
        break;
      case planner::FieldKind::choice:
        j[f.name] = f.get_choice(p);
        break;
    }
  }
  return j;
}

}  // namespace

nlohmann::json toJson(const PlannerSpec& s) {
  const planner::HapParams& p = s.params;
  nlohmann::json j = fieldsToJson(planner::hapFields(), p);
  j["name"] = s.name;
  j["slope_max_deg"] = radToDeg(std::atan(p.slope_max));
  j["budget"] = {{"iterations", s.budget.iterations},
                 {"rewire_random", s.budget.rewire_random},
                 {"rewire_root", s.budget.rewire_root}};
  j["follower"] = fieldsToJson(planner::followerFields(), s.follower);
  return j;
}

}  // namespace hapsim::scenarios
