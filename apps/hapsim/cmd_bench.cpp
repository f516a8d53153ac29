// hapsim bench physics|loop|lidar|oracle|planner|render: the flags of each bench and its output;
// the measurements are bench/ (bench/bench.h).

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/hapsim/assets.h"
#include "apps/hapsim/commands.h"
#include "apps/hapsim/render_run.h"
#include "apps/hapsim/run_output.h"
#include "bench/bench.h"
#include "planner/registry.h"

namespace hapsim::cli {
namespace {

// prints a bench's JSON object (`indent` as nlohmann::json::dump) and its failure, if any
int finish(const bench::Result& r, int indent) {
  std::cout << r.json.dump(indent) << "\n";
  if (r.failure.empty()) return kExitOk;
  std::cerr << r.failure << "\n";
  return kExitInternal;
}

}  // namespace

void addBenchPhysicsCommand(CLI::App& bench, Runner& run) {
  struct Options : bench::PhysicsOptions {
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand(
      "physics",
      "Steps/s and real-time factor at 240 Hz: heightfield vs mesh ground, vehicle variants");
  cmd->add_option("--terrain", o->terrain, "Terrain file (default: the shipped hills asset)");
  cmd->add_option("--sim-s", o->sim_s, "Simulated seconds per case")
      ->check(CLI::Range(0.1, 3600.0));
  cmd->add_option("--repeats", o->repeats, "Runs per case (median reported)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--only", o->only, "Run only the cases whose name contains this text");
  cmd->add_flag("--json", o->json, "Print one JSON object (pretty) and no progress lines");
  cmd->callback([o, &run] {
    run = [o] {
      if (o->terrain.empty()) o->terrain = assetPath("terrain/hills.ply");
      o->quiet = o->json;
      return finish(bench::benchPhysics(*o), o->json ? 2 : -1);
    };
  });
}

void addBenchLoopCommand(CLI::App& bench, Runner& run) {
  struct Options : bench::LoopOptions {
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand("loop",
                                   "Closed-loop real-time factor vs physics alone on a scenario "
                                   "(default: hills), rendering off");
  cmd->add_option("--scenario", o->scenario, "Scenario script (default: the shipped hills.lua)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--wheel-contact", o->wheel_contact,
                  "Wheel-ground contact: gjk (Bullet's), analytic, or both side by side")
      ->check(CLI::IsMember({"gjk", "analytic", "both"}));
  cmd->add_flag("--json", o->json, "Print one JSON object (pretty)");
  cmd->callback([o, &run] {
    run = [o] {
      if (o->scenario.empty()) o->scenario = scenarioPath("hills.lua");
      o->quiet = o->json;
      return finish(bench::benchLoop(*o), o->json ? 2 : -1);
    };
  });
}

void addBenchLidarCommand(CLI::App& bench, Runner& run) {
  struct Options : bench::LidarOptions {
    std::string terrain;  // default: hills and forest
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand(
      "lidar", "LiDAR scan time vs Bullet rayTest on the BVH mesh, hit agreement, map update time");
  cmd->add_option("--terrain", o->terrain, "Terrain file (default: the hills and forest assets)");
  cmd->add_option("--sensor", o->sensor, "LiDAR preset")->check(CLI::IsMember({"vlp16", "os32"}));
  cmd->add_option("--repeats", o->repeats, "Timed scans per position (median reported)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--bullet-repeats", o->bullet_repeats, "Timed Bullet scans per position")
      ->check(CLI::Range(1, 100));
  cmd->add_flag("--json", o->json, "Print one JSON object (pretty) and no progress lines");
  cmd->callback([o, &run] {
    run = [o] {
      if (o->terrain.empty())
        o->terrains = {assetPath("terrain/hills.ply"), assetPath("terrain/forest.glb")};
      else
        o->terrains = {o->terrain};
      o->quiet = o->json;
      return finish(bench::benchLidar(*o), o->json ? 2 : -1);
    };
  });
}

void addBenchOracleCommand(CLI::App& bench, Runner& run) {
  struct Options : bench::OracleOptions {
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand(
      "oracle", "The oracle's shortest feasible path on a large terrain: time against 1 s");
  cmd->add_option("--size", o->size, "Side of the square terrain (m)")
      ->check(CLI::Range(5.0, 200.0))
      ->capture_default_str();
  cmd->add_option("--resolution", o->resolution, "Lattice cell (m)")
      ->check(CLI::Range(0.05, 1.0))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "One JSON line");
  // one line with --json, else pretty
  cmd->callback(
      [o, &run] { run = [o] { return finish(bench::benchOracle(*o), o->json ? -1 : 2); }; });
}

void addBenchPlannerCommand(CLI::App& bench, Runner& run) {
  struct Options : bench::PlannerOptions {
    std::vector<std::string> sets;  // --from-run: scenario overrides (key.path=value)
    std::string planner;            // --from-run: replaces planner.name
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand(
      "planner",
      "HAP tick time (p50/p99) and HAP vs Full Tree memory over the same drive; with --from-run, "
      "a real closed-loop run's ticks replayed");
  auto* length =
      cmd->add_option("--length", o->length, "Drive length (m); the paper's scenario 1 is ~35 m")
          ->check(CLI::Range(5.0, 500.0));
  cmd->add_option("--repeats", o->repeats,
                  "Replays of the drive per mode (per-tick minimum); with --from-run, of the "
                  "recorded ticks (every tick of every replay counts)")
      ->check(CLI::Range(1, 50));
  cmd->add_option("--seed", o->seed,
                  "Planner RNG seed; with --from-run it replaces the scenario's seed");
  auto* from_run = cmd->add_option("--from-run", o->from_run,
                                   "Scenario script: run it closed loop (rendering off), record "
                                   "every planner tick's inputs, replay those ticks")
                       ->check(CLI::ExistingFile)
                       ->excludes(length);
  cmd->add_option("--set", o->sets, "With --from-run: override a scenario key (repeatable)")
      ->needs(from_run);
  cmd->add_option(
         "--planner", o->planner,
         "With --from-run: the planner to run (replaces planner.name): " + planner::plannerNames())
      ->needs(from_run);
  cmd->add_flag("--json", o->json, "Print one JSON object (pretty) and no progress lines");
  cmd->callback([o, cmd, &run] {
    o->seed_given = cmd->count("--seed") > 0;
    run = [o] {
      if (!o->from_run.empty()) o->overrides = commandLineOverrides(o->sets, o->planner);
      o->quiet = o->json;
      return finish(bench::benchPlanner(*o), o->json ? 2 : -1);
    };
  });
}

void addBenchRenderCommand(CLI::App& bench, Runner& run) {
  struct Options : bench::RenderOptions {
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  o->msaa = kFrameMsaa;  // final.png uses kFinalMsaa
  auto* cmd = bench.add_subcommand(
      "render", "Headless frame cost (incl. PNG) and the share of a run spent rendering");
  cmd->add_option("--size", o->size, "Frame side (px)")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  cmd->add_option("--frames", o->frames, "Timed frames (median)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--sim-s", o->sim_s, "Simulated seconds of the bare-physics share run")
      ->check(CLI::Range(1.0, 600.0))
      ->capture_default_str();
  cmd->add_option("--scenario", o->scenario, "Scenario of the share run (in scenarios/)")
      ->capture_default_str();
  cmd->add_option("--repeats", o->repeats,
                  "Runs of each case in the share measurement (median); 0: frame cost only")
      ->check(CLI::Range(0, 20))
      ->capture_default_str();
  cmd->add_option("--every", o->every_s, "Sim seconds between frames in the share run")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  cmd->add_option("--msaa", o->msaa, "Multisampling (0: none)")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  cmd->add_option("--layers", o->layers, "Layers drawn (as hapsim demo --layers)")
      ->capture_default_str();
  cmd->add_flag("--pin-threads", o->pin_threads,
                "Share runs: the simulation thread on one CPU, the others on a second");
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->callback([o, &run] {
    run = [o] {
      o->terrain = assetPath("terrain/hills.ply");
      o->scenario_path = scenarioPath(o->scenario);
      const bench::Result r = bench::benchRender(*o);
      if (o->json) return finish(r, 2);
      bench::printRenderSummary(r.json);
      if (r.failure.empty()) return kExitOk;
      std::cerr << r.failure << "\n";
      return kExitInternal;
    };
  });
}

}  // namespace hapsim::cli
