#include "scenarios/json_io.h"

#include <cmath>

#include "core/units.h"

namespace hapsim::scenarios {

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
          {"overhang_window", d.overhang_window}};
}

nlohmann::json toJson(const PlannerSpec& s) {
  const planner::HapParams& p = s.params;
  const planner::FollowerParams& f = s.follower;
  // JSON has no infinity: slope_sum_max = inf is written as the string "inf", as Lua accepts it
  const nlohmann::json beta =
      std::isinf(p.slope_sum_max) ? nlohmann::json("inf") : nlohmann::json(p.slope_sum_max);
  return {
      {"name", s.name},
      {"mode", planner::toString(p.mode)},
      {"window_size", p.window_size},
      {"step", p.step},
      {"neighbor_radius", p.neighbor_radius},
      {"min_node_distance", p.min_node_distance},
      {"goal_bias", p.goal_bias},
      {"sample_retries", p.sample_retries},
      {"slope_max", p.slope_max},
      {"slope_max_deg", radToDeg(std::atan(p.slope_max))},
      {"slope_sum_max", beta},
      {"meta_segments", p.meta_segments},
      {"meta_segment_length", p.meta_segment_length},
      {"footprint_half_width", p.footprint_half_width},
      {"unknown_is_infeasible", p.unknown_is_infeasible},
      {"saturation_sectors", p.saturation_sectors},
      {"sector_rule", planner::toString(p.sector_rule)},
      {"saturate_leaves_only", p.saturate_leaves_only},
      {"hazard_mode", planner::toString(p.hazard_mode)},
      {"hazard_radius", p.hazard_radius},
      {"soft_hazard_radius", p.soft_hazard_radius},
      {"soft_max_penalty", p.soft_max_penalty},
      {"soft_regression", p.soft_regression},
      {"frontier_radius", p.frontier_radius},
      {"frontier_known_max", p.frontier_known_max},
      {"min_local_candidates", p.min_local_candidates},
      {"visited_radius", p.visited_radius},
      {"cost_model", planner::toString(p.cost_model)},
      {"cost_w_length", p.cost_w_length},
      {"cost_w_gradient", p.cost_w_gradient},
      {"cost_lambda", p.cost_lambda},
      {"decide_on", planner::toString(p.decide_on)},
      {"root_change_distance", p.root_change_distance},
      {"subgoal_tolerance", p.subgoal_tolerance},
      {"subgoal_switch_margin", p.subgoal_switch_margin},
      {"goal_tolerance", p.goal_tolerance},
      {"no_frontier_patience", p.no_frontier_patience},
      {"graph_vertex_spacing", p.graph_vertex_spacing},
      {"graph_edge_radius", p.graph_edge_radius},
      {"shortcut_path", p.shortcut_path},
      {"smooth_passes", p.smooth_passes},
      {"budget",
       {{"iterations", s.budget.iterations},
        {"rewire_random", s.budget.rewire_random},
        {"rewire_root", s.budget.rewire_root}}},
      {"follower",
       {{"max_speed", f.max_speed},
        {"max_accel", f.max_accel},
        {"max_decel", f.max_decel},
        {"max_yaw_rate", f.max_yaw_rate},
        {"max_yaw_accel", f.max_yaw_accel},
        {"lookahead_min", f.lookahead_min},
        {"lookahead_gain", f.lookahead_gain},
        {"max_lat_accel", f.max_lat_accel},
        {"slope_full_slow", f.slope_full_slow},
        {"slope_speed_min_ratio", f.slope_speed_min_ratio},
        {"rotate_in_place_angle", f.rotate_in_place_angle},
        {"stop_distance", f.stop_distance}}},
  };
}

}  // namespace hapsim::scenarios
