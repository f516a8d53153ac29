// hapsim tilt: tilt-table and incline rigs, measured next to the rigid-body statics.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/hapsim/commands.h"
#include "core/units.h"
#include "engine/rigs.h"
#include "scenarios/json_io.h"
#include "scenarios/vehicle_schema.h"

namespace hapsim::cli {

namespace {

struct TiltOptions {
  std::string vehicle_file;
  bool json = false;
  std::vector<double> mus{0.3, 0.5, 0.7};
  std::string ground = "box";  // box | triangles
  std::string wheel_contact;   // gjk | analytic; empty: the world's default
};

int runTilt(const TiltOptions& o) {
  const engine::VehicleDef d =
      o.vehicle_file.empty() ? engine::defaultScout2() : scenarios::loadVehicleFile(o.vehicle_file);
  const engine::VehicleStatics st = engine::computeStatics(d);
  engine::RigGround ground;
  ground.triangles = o.ground == "triangles";
  if (!o.wheel_contact.empty())
    ground.wheel_contact =
        o.wheel_contact == "gjk" ? engine::WheelContact::kGjk : engine::WheelContact::kAnalytic;
  engine::TiltTableDef table;
  table.ground = ground;
  engine::InclineDef incline;
  incline.ground = ground;
  const engine::TiltResult lat = engine::tiltLateral(d, table);
  const engine::TiltResult pitch = engine::tiltPitch(d, table);
  nlohmann::json climb = nlohmann::json::array();
  for (double mu : o.mus) {
    const double measured = engine::maxClimbDeg(d, mu, incline);
    // traction limit atan(μ - f_r) with no rolling resistance in the model (f_r = 0), capped by
    // the torque limit
    const double analytic = std::min(std::atan(mu) * kRadToDeg, st.torque_climb_deg);
    climb.push_back({{"mu", mu}, {"measured_deg", measured}, {"analytic_deg", analytic}});
  }
  nlohmann::json j = {
      {"tip_deg", lat.tip_deg},
      {"tip_lift_deg", lat.lift_deg},
      {"tip_analytic_deg", st.tip_deg},
      {"tip_lever_m", st.lateral_lever},
      {"pitch_over_deg", pitch.tip_deg},
      {"pitch_over_lift_deg", pitch.lift_deg},
      {"pitch_over_analytic_deg", st.pitch_over_deg},
      {"pitch_over_lever_m", st.rear_lever},
      {"com_height_m", d.com_height},
      {"torque_climb_deg", st.torque_climb_deg},
      {"rolling_resistance", 0.0},
      // the formulas hold the chassis rigid on its wheels; a suspended one leans on its springs
      {"analytic_model", "rigid body on rigid axles"},
      {"climb", climb},
      {"ground", o.ground},
      {"wheel_contact", engine::toString(ground.wheel_contact)},
      {"vehicle", scenarios::toJson(d)},
  };
  if (!lat.tipped || !pitch.tipped) j["warning"] = "did not tip before the rig's max angle";
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf(
      "vehicle %s: %s axle, %s wheels, %.1f kg, CoM height %.3f m; ground %s, %s wheel contact\n",
      d.name.c_str(), d.axle == engine::Axle::kRigid ? "rigid" : "suspended",
      d.wheel_shape == engine::WheelShape::kCylinder ? "cylinder" : "sphere", d.mass, d.com_height,
      o.ground.c_str(), engine::toString(ground.wheel_contact));
  std::printf("%-16s %10s %12s   %s\n", "rig", "measured", "analytic", "formula");
  std::printf("%-16s %8.2f deg %8.2f deg   atan(lever %.3f m / H %.3f m); wheel lift at %.2f deg\n",
              "lateral tip", lat.tip_deg, st.tip_deg, st.lateral_lever, d.com_height, lat.lift_deg);
  std::printf(
      "%-16s %8.2f deg %8.2f deg   atan(rear lever %.3f m / H %.3f m); wheel lift at %.2f deg\n",
      "pitch-over", pitch.tip_deg, st.pitch_over_deg, st.rear_lever, d.com_height, pitch.lift_deg);
  if (d.axle == engine::Axle::kSuspended)
    std::printf(
        "(the analytic column is the rigid-body statics: a suspended chassis leans on its springs "
        "as the rig tilts, moving its CoM toward the lower wheels, so it tips and pitches over "
        "earlier than that)\n");
  for (const auto& c : climb) {
    char label[32];
    std::snprintf(label, sizeof label, "climb mu=%.2f", c["mu"].get<double>());
    std::printf("%-16s %8.2f deg %8.2f deg   min(atan(mu - f_r), torque limit %.1f deg), f_r = 0\n",
                label, c["measured_deg"].get<double>(), c["analytic_deg"].get<double>(),
                st.torque_climb_deg);
  }
  return kExitOk;
}

}  // namespace

void addTiltCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<TiltOptions>();
  auto* cmd = parent.add_subcommand(
      "tilt",
      "Tilt-table (lateral tip, pitch-over) and incline (max grade per μ) rigs, measured "
      "next to the analytic rigid-body values");
  cmd->add_option("--vehicle", o->vehicle_file, "Vehicle definition (Lua file returning a table)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mu", o->mus, "Tyre friction values for the incline rig")->delimiter(',');
  cmd->add_option("--ground", o->ground,
                  "Plate: a static box, or a flat heightfield of 0.1 m triangles (as terrain)")
      ->check(CLI::IsMember({"box", "triangles"}));
  cmd->add_option("--wheel-contact", o->wheel_contact,
                  "Cylinder wheel vs triangles: Bullet's GJK or the analytic tread contact "
                  "(default: the world's, gjk); only the triangle plate uses it")
      ->check(CLI::IsMember({"gjk", "analytic"}));
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &run] { run = [o] { return runTilt(*o); }; });
}

}  // namespace hapsim::cli
