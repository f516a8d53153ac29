#include "scenarios/vehicle_schema.h"

#include <lua.hpp>

#include "core/input_error.h"
#include "scenarios/lua_state.h"
#include "scenarios/table_reader.h"

namespace hapsim::scenarios {

using engine::Axle;
using engine::VehicleDef;
using engine::WheelShape;

const char* const* vehiclePresets() {
  static const char* const kNames[] = {"scout2", nullptr};
  return kNames;
}

VehicleDef vehiclePreset(const std::string& name, const std::string& where) {
  if (name == "scout2") return engine::defaultScout2();
  throw InputError(where + ": unknown vehicle preset \"" + name + "\" (expected one of: scout2)");
}

VehicleDef readVehicle(TableReader& t) {
  std::string preset = "scout2";
  t.choice("preset", preset, {"scout2"});
  VehicleDef d = vehiclePreset(preset, t.path());
  t.string("name", d.name);
  // ranges are sanity bounds for a ground robot; validate() adds the geometric consistency checks
  t.number("mass", d.mass, 1, 5000, "kg");
  t.number("wheel_mass", d.wheel_mass, 0.01, 500, "kg");
  t.number("length", d.length, 0.05, 10, "m");
  t.number("width", d.width, 0.05, 10, "m");
  t.number("height", d.height, 0.05, 10, "m");
  t.number("ground_clearance", d.ground_clearance, 0.001, 5, "m");
  t.number("com_height", d.com_height, 0.01, 5, "m");
  t.number("com_x", d.com_x, -5, 5, "m");
  t.number("wheelbase", d.wheelbase, 0.05, 10, "m");
  t.number("track", d.track, 0.05, 10, "m");
  t.number("wheel_radius", d.wheel_radius, 0.01, 2, "m");
  t.number("wheel_width", d.wheel_width, 0.005, 2, "m");
  std::string shape, axle;
  if (t.choice("wheel_shape", shape, {"cylinder", "sphere"}))
    d.wheel_shape = shape == "sphere" ? WheelShape::kSphere : WheelShape::kCylinder;
  if (t.choice("axle", axle, {"rigid", "suspended"}))
    d.axle = axle == "suspended" ? Axle::kSuspended : Axle::kRigid;
  std::string contact;
  if (t.choice("wheel_contact", contact, {"gjk", "analytic"}))
    d.wheel_contact =
        contact == "analytic" ? engine::WheelContact::kAnalytic : engine::WheelContact::kGjk;
  t.number("suspension_travel", d.suspension_travel, 0.001, 1, "m");
  t.number("suspension_stiffness", d.suspension_stiffness, 1, 1e7, "N/m");
  t.number("suspension_damping", d.suspension_damping, 0, 1e6, "N s/m");
  t.number("wheel_friction", d.wheel_friction, 0, 5);
  t.number("motor_torque_max", d.motor_torque_max, 0.01, 1e5, "N m");
  t.number("speed_max", d.speed_max, 0.01, 50, "m/s");
  t.number("yaw_rate_max", d.yaw_rate_max, 0.01, 20, "rad/s");
  t.finish();
  try {
    engine::validate(d, t.path());
  } catch (const InputError& e) {
    // "vehicle.track: ..." -> point at the line of the offending field
    const std::string msg = e.what();
    const auto dot = msg.find('.'), colon = msg.find(':');
    const std::string field = dot < colon ? msg.substr(dot + 1, colon - dot - 1) : "";
    throw InputError(t.where(field.c_str()) + msg);
  }
  return d;
}

VehicleDef loadVehicleFile(const std::string& path) {
  LuaState lua;
  lua.runFile(path);
  if (lua_type(lua.L(), -1) == LUA_TSTRING) return vehiclePreset(lua_tostring(lua.L(), -1), path);
  if (!lua_istable(lua.L(), -1))
    throw InputError(path +
                     ": expected the script to return a vehicle table or a preset name, got " +
                     luaL_typename(lua.L(), -1));
  TableReader t(lua, -1, "vehicle");
  return readVehicle(t);
}

}  // namespace hapsim::scenarios
