// hapsim run: one closed-loop run of a scenario script into a run folder (docs/cli.md).

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/hapsim/commands.h"
#include "apps/hapsim/run_output.h"
#include "planner/registry.h"
#include "scenarios/runner.h"
#include "scenarios/scenario.h"

namespace hapsim::cli {

namespace {

struct RunOptions {
  std::string scenario;
  std::string out;  // default runs/<name>
  std::optional<uint64_t> seed;
  std::vector<std::string> sets;
  std::string planner;  // --planner: replaces planner.name
  RenderRunOptions render;
  bool quiet = false;
  bool force = false;
};

int runRun(const RunOptions& o) {
  const std::vector<scenarios::Override> overrides = commandLineOverrides(o.sets, o.planner);
  scenarios::Scenario sc = scenarios::loadScenario(o.scenario, overrides, o.seed);
  const std::string out = o.out.empty() ? "runs/" + sc.spec.name : o.out;
  return runAndWrite(sc, {out, o.render, o.quiet, o.force});
}

}  // namespace

void addRunCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd =
      parent.add_subcommand("run", "One closed-loop run of a scenario script into a run folder");
  cmd->add_option("scenario", o->scenario, "Scenario script (.lua)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Run folder (default runs/<scenario name>)");
  cmd->add_option("--seed", o->seed, "Replaces the scenario's seed");
  cmd->add_option("--set", o->sets,
                  "Override a scenario key: --set planner.slope_max_deg=18 (repeatable)");
  cmd->add_option("--planner", o->planner,
                  "Planner to run (replaces planner.name): " + planner::plannerNames());
  addRenderOptions(*cmd, o->render);
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->add_flag("--force", o->force,
                "Write into a non-empty --out folder that hapsim did not write (no .hapsim mark)");
  cmd->callback([o, &run] { run = [o] { return runRun(*o); }; });
}

}  // namespace hapsim::cli
