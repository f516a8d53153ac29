// hapsim demo: the README's main job. Drives the default vehicle across the shipped hills terrain
// to a goal with a go-to-point controller (no planner yet: the vehicle sees no map) and writes a
// run folder: result.json and trajectory.csv.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/hapsim/assets.h"
#include "scenarios/atomic_file.h"
#include "apps/hapsim/commands.h"
#include "scenarios/json_io.h"
#include "apps/hapsim/render_run.h"
#include "engine/hash.h"
#include "engine/input_error.h"
#include "engine/terrain_io.h"
#include "engine/vehicle_sim.h"

namespace hapsim::cli {

namespace {

struct DemoOptions {
  std::string out = "runs/demo";
  std::string terrain;  // default: the shipped hills asset
  double start_x = -13, start_y = -13, goal_x = 13, goal_y = 13;
  double speed = 1.0;          // cruise speed (m/s)
  double goal_tolerance = 0.5; // (m)
  double time_limit = 120;     // sim seconds
  bool json = false;
  bool quiet = false;
  RenderRunOptions render;  // final.png, frames, video and report.html (render_run.h)
};

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kHeadingGain = 2.0;   // yaw rate per rad of heading error (1/s)
constexpr double kSlowRadius = 2.0;    // slow down within this distance of the goal (m)
constexpr double kTurnInPlace = 0.8;   // heading error above which the vehicle stops to turn (rad)
constexpr double kLogPeriod = 0.1;     // trajectory sample period (s)

engine::DriveCommand goTo(const engine::VehicleSample& s, const Eigen::Vector2d& goal, double speed) {
  const Eigen::Vector2d d = goal - s.position.head<2>();
  const double err = std::remainder(std::atan2(d.y(), d.x()) - s.yaw, 2 * M_PI);
  const double v = std::abs(err) > kTurnInPlace ? 0.0 : speed * std::min(1.0, d.norm() / kSlowRadius);
  return {v, kHeadingGain * err};
}

int runDemo(const DemoOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const std::string path = o.terrain.empty() ? assetPath("terrain/hills.ply") : o.terrain;
  const engine::Terrain terrain = engine::loadTerrain(path);
  const engine::VehicleDef vehicle = engine::defaultScout2();
  const Eigen::Vector2d goal(o.goal_x, o.goal_y);
  const double yaw0 = std::atan2(o.goal_y - o.start_y, o.goal_x - o.start_x);
  engine::VehicleSim sim(terrain, vehicle, {o.start_x, o.start_y, yaw0});

  std::ostringstream csv;
  csv << "t,x,y,z,roll,pitch,yaw,v,omega,ltr\n";
  Fnv1a traj_hash;
  double path_length = 0;
  Eigen::Vector2d last_xy(o.start_x, o.start_y);
  double next_log = 0;
  bool reached = false;
  while (sim.time() < o.time_limit && sim.monitor().outcome() == engine::Outcome::kNone) {
    const engine::VehicleSample& s = sim.monitor().last();
    if (sim.world().steps() > 0 && (s.position.head<2>() - goal).norm() < o.goal_tolerance) {
      reached = true;
      break;
    }
    sim.vehicle().setCommand(goTo(s, goal, o.speed));
    sim.step();
    const engine::VehicleSample& n = sim.monitor().last();
    path_length += (n.position.head<2>() - last_xy).norm();
    last_xy = n.position.head<2>();
    if (n.t + 1e-9 >= next_log) {
      next_log += kLogPeriod;
      char line[256];
      std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", n.t,
                    n.position.x(), n.position.y(), n.position.z(), n.roll * kRadToDeg,
                    n.pitch * kRadToDeg, n.yaw * kRadToDeg, n.v, n.omega, n.ltr);
      csv << line;
      traj_hash.bytes(line, std::strlen(line));
    }
  }
  const engine::Outcome monitor_outcome = sim.monitor().outcome();
  const std::string outcome = reached ? "reached"
                              : monitor_outcome != engine::Outcome::kNone ? engine::toString(monitor_outcome)
                                                                          : "timeout";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const nlohmann::json result = {
      {"scenario", "demo (physics only: go-to-point controller, no planner)"},
      {"seed", 0},
      {"terrain", path},
      {"outcome", outcome},
      {"outcome_reason", reached ? "within goal_tolerance" : sim.monitor().reason()},
      {"sim_time_s", sim.time()},
      {"wall_time_s", wall},
      {"rtf", sim.time() / wall},
      {"path_length_m", path_length},
      {"max_roll_deg", sim.monitor().maxAbsRoll() * kRadToDeg},
      {"max_pitch_deg", sim.monitor().maxAbsPitch() * kRadToDeg},
      {"max_abs_ltr", sim.monitor().maxAbsLtr()},
      {"trajectory_hash", traj_hash.hex()},
      {"final_state_hash", [&] {
         Fnv1a h;
         h.value(sim.stateHash());
         return h.hex();
       }()},
      {"params",
       {{"start", {o.start_x, o.start_y}}, {"goal", {o.goal_x, o.goal_y}}, {"speed", o.speed},
        {"goal_tolerance", o.goal_tolerance}, {"time_limit", o.time_limit}, {"vehicle", scenarios::toJson(vehicle)}}},
  };
  std::filesystem::create_directories(o.out);
  hapsim::writeFileAtomic(o.out + "/trajectory.csv", csv.str());
  hapsim::writeFileAtomic(o.out + "/result.json", result.dump(2) + "\n");
  if (const int rc = renderRunFolder(o.out, {&terrain, &vehicle, {o.start_x, o.start_y}, goal}, o.render, o.quiet || o.json))
    return rc;
  if (o.json) std::cout << result.dump(2) << "\n";
  else if (!o.quiet)
    std::printf("%s after %.1f s sim (%.2f s wall, %.0fx real time), %.1f m driven, max roll %.1f deg, "
                "max pitch %.1f deg -> %s/\n",
                outcome.c_str(), sim.time(), wall, sim.time() / wall, path_length,
                sim.monitor().maxAbsRoll() * kRadToDeg, sim.monitor().maxAbsPitch() * kRadToDeg, o.out.c_str());
  return reached ? kExitOk : kExitOutcome;
}

}  // namespace

void addDemoCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<DemoOptions>();
  auto* cmd = parent.add_subcommand(
      "demo", "The main job: drive the default vehicle across the hills terrain to a goal and write "
              "a run folder (result.json, trajectory.csv)");
  cmd->add_option("--out", o->out, "Run folder to write")->capture_default_str();
  cmd->add_option("--terrain", o->terrain, "Terrain file (default: the shipped hills asset)");
  cmd->add_option("--time-limit", o->time_limit, "Sim seconds before 'timeout'")->check(CLI::Range(0.1, 36000.0));
  cmd->add_flag("--json", o->json, "Print result.json to stdout");
  cmd->add_flag("--quiet", o->quiet, "Print nothing on success");
  addRenderOptions(*cmd, o->render);
  cmd->callback([o, &run] { run = [o] { return runDemo(*o); }; });
}

}  // namespace hapsim::cli
