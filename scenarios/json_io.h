#pragma once
// JSON views of hapsim's definition structs, for --json outputs and result files.

#include <nlohmann/json.hpp>

#include "engine/elevation_map.h"
#include "engine/lidar.h"
#include "engine/vehicle_def.h"
#include "scenarios/planner_schema.h"

namespace hapsim::scenarios {

nlohmann::json toJson(const engine::VehicleDef& d);
nlohmann::json toJson(const engine::LidarDef& d);
nlohmann::json toJson(const engine::ElevationMapDef& d);
/// The planner table: HapParams, budget and follower, with the names of the Lua schema.
nlohmann::json toJson(const PlannerSpec& p);

}  // namespace hapsim::scenarios
