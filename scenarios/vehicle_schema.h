#pragma once
// The Lua schema of a vehicle definition: a preset name, or a table of VehicleDef fields on top of
// a preset. Used by vehicle files (`hapsim tilt --vehicle FILE.lua`) and scenario `vehicle` keys.
//
//   return { preset = "scout2", com_height = 0.30, wheel_shape = "sphere", axle = "suspended" }

#include <string>

#include "engine/vehicle_def.h"

namespace hapsim::scenarios {

class TableReader;

/// Names of the built-in vehicles ("scout2").
const char* const* vehiclePresets();
/// A preset by name; throws InputError naming `where` for an unknown one.
engine::VehicleDef vehiclePreset(const std::string& name, const std::string& where);

/// Reads a vehicle table (all keys checked, unknown keys rejected) and validates the result.
engine::VehicleDef readVehicle(TableReader& t);

/// Loads a vehicle file: a Lua script returning a vehicle table or a preset name.
engine::VehicleDef loadVehicleFile(const std::string& path);

}  // namespace hapsim::scenarios
