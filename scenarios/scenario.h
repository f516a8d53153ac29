#pragma once
// ScenarioSpec: a scenario script turned into a plain struct (the names of docs/lua-api.md), and
// Scenario: the spec together with the Lua state that keeps the script's callbacks alive.
//
// A scenario script returns a table:
//   return {
//     name = "hills", seed = 1,
//     terrain = { file = "../assets/terrain/hills.ply" },   -- or generate = { kind = "hills" }
//     start = { x = -12, y = -12, yaw = 0.78 }, goal = { x = 12, y = 12 }, goal_tolerance = 0.5,
//     vehicle = "scout2", lidar = "vlp16", map = { width = 12, height = 12, resolution = 0.1 },
//     planner = { mode = "hap", slope_max_deg = 20 },
//     limits = { sim_time_s = 300 }, render = { every_s = 0 },
//     on_start = function(sim) end, on_tick = function(sim, t) end, on_event = function(sim, ev)
//     end,
//   }
// docs/lua-api.md documents every key.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/elevation_map.h"
#include "engine/lidar.h"
#include "engine/monitor.h"
#include "engine/terrain_gen.h"
#include "engine/terrain_io.h"
#include "engine/vehicle_def.h"
#include "engine/vehicle_sim.h"
#include "scenarios/lua_state.h"
#include "scenarios/planner_schema.h"
#include "scenarios/scenario_hooks.h"

namespace hapsim::scenarios {

/// Where a mesh obstacle goes: set on the ground at (x, y), or kept in its file's coordinates.
enum class Placement { kGround, kWorld };

/// A static obstacle the scenario adds to the terrain.
struct ObstacleSpec {
  std::string kind = "cylinder";  // cylinder | box | mesh | canopy
  std::string file;               // mesh: a terrain-like file whose ground becomes the obstacle
  Placement placement = Placement::kGround;
  double x = 0, y = 0;              // kGround: the spot on the ground (m)
  double yaw = 0;                   // kGround: about the spot; kWorld: about the world z axis (rad)
  Eigen::Vector3d offset{0, 0, 0};  // kWorld (mesh only): added after yaw (m)
  double radius = 0.2;              // cylinder (m)
  double height = 1.0;              // cylinder, box (m)
  double size_x = 1.0, size_y = 1.0;  // box footprint (m)
  double scale = 1.0;                 // mesh
  // canopy: a trunk from the ground to canopy_top and a disc of foliage from canopy_base to
  // canopy_top (heights above the ground at (x, y); m)
  double trunk_radius = 0.2;
  double canopy_base = 1.2, canopy_top = 3.0;
  double canopy_radius = 5.0;
};

struct TerrainSpec {
  std::string file;  // resolved path (relative paths are taken from the script's folder)
  engine::TerrainLoadOptions load;
  std::optional<engine::TerrainGenOptions> generate;  // instead of a file
  double friction = 1.0;                              // ground μ
  std::vector<ObstacleSpec> obstacles;
};

struct LimitsSpec {
  double sim_time_s = 300;  // the run times out after this much simulated time (s)
  engine::MonitorDef monitor;
};

struct RenderSpec {
  int width = 1024, height = 1024;  // pixels of final.png and frames
  double every_s = 0;               // a frame every this many sim seconds (0 = final.png only)
  std::vector<std::string> layers;  // empty = all
  bool video = false;               // video.mp4 from the frames (needs every_s > 0 and ffmpeg)
};

struct ScenarioSpec {
  std::string name;
  std::string file;                // the script
  std::string source;              // the script's text (copied into the run folder)
  std::vector<LuaModule> modules;  // the lib/ modules it required (copied beside it)
  uint64_t seed = 1;
  TerrainSpec terrain;
  engine::StartPose start;
  std::vector<Eigen::Vector2d> goals;  // visited in order
  double goal_tolerance = 0.5;         // (m)
  engine::VehicleDef vehicle = engine::defaultScout2();
  engine::LidarDef lidar = engine::vlp16();
  engine::ElevationMapDef map;
  PlannerSpec planner;
  LimitsSpec limits;
  RenderSpec render;
  double tick_every_s = 0.1;  // on_tick period (s)
};

/// A loaded scenario: the spec, its built terrain, the script's Lua state and its callbacks as
/// the run loop calls them.
struct Scenario {
  ScenarioSpec spec;
  engine::Terrain terrain;               // built by loadScenario (buildTerrain)
  std::unique_ptr<LuaState> lua;         // keeps on_start / on_tick / on_event alive
  std::unique_ptr<ScenarioHooks> hooks;  // on_start / on_tick / on_event (scenarios/lua_hooks.h)
};

/// One `--set key.path=value` override (value parsed as a Lua literal: number, true/false, or a
/// string otherwise).
struct Override {
  std::string path;
  std::string value;
};

/// Parses "key.path=value"; throws InputError naming the flag.
Override parseOverride(const std::string& text);

/// Runs the script, applies the overrides, reads and validates everything (terrain file present,
/// start and goals on the terrain's extent, ...). Throws InputError("file:line: ...").
/// `seed`, when set, replaces the script's seed.
Scenario loadScenario(const std::string& path, const std::vector<Override>& overrides = {},
                      std::optional<uint64_t> seed = std::nullopt);

/// Only the script and its schema, with the overrides: what loadScenario checks before it builds
/// the terrain (a sweep checks each run's `set` this way before it starts any).
ScenarioSpec loadScenarioSpec(const std::string& path, const std::vector<Override>& overrides = {});

/// The same from a string (tests); `name` stands in for the file name, relative terrain paths
/// are taken from `dir`.
Scenario loadScenarioString(const std::string& code, const std::string& name,
                            const std::string& dir, const std::vector<Override>& overrides = {},
                            std::optional<uint64_t> seed = std::nullopt);

/// The script and its schema alone, as loadScenarioString without building the terrain or
/// checking poses (the scenario fuzzer, tests/fuzz); `instruction_budget` as LuaState's.
Scenario readScenarioString(const std::string& code, const std::string& name,
                            const std::string& dir, long instruction_budget);

class TableReader;

/// The scenario schema's readers, for other scripts that name terrains and sensors the same way
/// (`hapsim validate`): a `terrain` table (relative paths from `dir`); and the `lidar` (a preset
/// name or a table) and `map` keys of `t`, each checked, errors naming `prefix`.lidar / .map.
/// Unknown keys are left for the caller's TableReader::finish().
void readTerrainTable(TableReader& t, TerrainSpec& s, const std::string& dir);
void readSensing(TableReader& t, const std::string& prefix, engine::LidarDef& lidar,
                 engine::ElevationMapDef& map);

/// Builds the terrain a spec names: loads or generates it and adds the scenario's obstacles.
/// Throws InputError naming the script.
engine::Terrain buildTerrain(const ScenarioSpec& spec);

/// Checks the poses against a built terrain: start and goals on the ground's extent and not
/// inside an obstacle. Throws InputError naming the script and the key.
void checkPoses(const ScenarioSpec& spec, const engine::Terrain& terrain);

}  // namespace hapsim::scenarios
