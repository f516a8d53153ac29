#pragma once
// JSON views of hapsim's definition structs, for --json outputs and result files.

#include <nlohmann/json.hpp>

#include "engine/vehicle_def.h"

namespace hapsim::cli {

nlohmann::json toJson(const engine::VehicleDef& d);

}  // namespace hapsim::cli
