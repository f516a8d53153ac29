#pragma once
// The benchmarks behind `hapsim bench ...`, one file each: every one measures a part side by side
// with its alternative and returns one JSON object (docs/cli.md has the fields). The command
// resolves default paths and prints; progress lines go to stderr unless `quiet`.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace hapsim::bench {

/// A bench's output: its JSON object, and when one of its own checks failed, one line saying
/// which (the command prints it on stderr and exits 3).
struct Result {
  nlohmann::json json;
  std::string failure;
};

/// physics: Bullet steps/s of the vehicle weaving on a terrain, per ground and vehicle variant.
struct PhysicsOptions {
  std::string terrain;  ///< terrain file
  double sim_s = 20.0;  ///< simulated seconds per case
  int repeats = 3;      ///< median of this many runs per case
  std::string only;     ///< run only the cases whose name contains this
  bool quiet = false;
};
Result benchPhysics(const PhysicsOptions& o);

/// loop: the closed loop's real-time factor next to physics alone, per wheel contact.
struct LoopOptions {
  std::string scenario;                ///< scenario script
  std::string wheel_contact = "both";  ///< gjk | analytic | both
  bool quiet = false;
};
Result benchLoop(const LoopOptions& o);

/// lidar: the Embree scan vs Bullet's rayTest, their agreement, the map update.
struct LidarOptions {
  std::vector<std::string> terrains;  ///< terrain files
  std::string sensor = "vlp16";       ///< vlp16 | os32
  int repeats = 20;                   ///< timed scans per position (median)
  int bullet_repeats = 4;             ///< timed Bullet scans per position
  bool quiet = false;
};
Result benchLidar(const LidarOptions& o);

/// oracle: the shortest feasible path on a large generated terrain.
struct OracleOptions {
  double size = 50.0;         ///< side of the square terrain (m)
  double resolution = 0.1;    ///< lattice cell (m)
  double slope_max_deg = 35;  ///< α of the shipped scenarios
};
Result benchOracle(const OracleOptions& o);

/// planner: HAP tick time and HAP vs Full Tree memory over one scripted drive, or (from_run) a
/// real closed-loop run's ticks replayed.
struct PlannerOptions {
  double length = 35.0;     ///< scripted drive (m)
  int repeats = 5;          ///< replays per mode, or of the recorded ticks
  std::uint64_t seed = 1;   ///< planner RNG seed
  bool seed_given = false;  ///< from_run: the seed replaces the scenario's
  std::string from_run;     ///< scenario script whose run is recorded and replayed
  std::vector<scenarios::Override> overrides;  ///< from_run: scenario overrides
  bool quiet = false;
};
Result benchPlanner(const PlannerOptions& o);

/// render: frame cost and the share of a real run spent on pictures.
struct RenderOptions {
  std::string terrain;                ///< terrain of the synthetic frames (the hills asset)
  std::string scenario = "demo.lua";  ///< the share run's scenario, as named in the JSON
  std::string scenario_path;          ///< and its file
  int size = 1024;                    ///< px
  int frames = 10;                    ///< timed frames (median)
  double sim_s = 30;                  ///< simulated seconds of the bare-physics share run
  int repeats = 5;                    ///< runs of each share case (median); 0: frame cost only
  double every_s = 1.0;               ///< a frame every this many simulated seconds
  int msaa = 0;                       ///< multisampling of the frames
  std::string layers = "all";
  bool pin_threads = false;  ///< the share runs' threads on two fixed CPUs
};
Result benchRender(const RenderOptions& o);
/// The human-readable lines of a benchRender() result, on stdout.
void printRenderSummary(const nlohmann::json& j);

}  // namespace hapsim::bench
