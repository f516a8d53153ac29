// hapsim demo: the README's main job — the default scenario (scenarios/demo.lua: HAP driving the
// Scout across the hills) to a run folder with final.png and report.html. The same as
// `hapsim run scenarios/demo.lua --out DIR`, without having to know where the scripts live.

#include <memory>

#include "apps/hapsim/assets.h"
#include "apps/hapsim/commands.h"
#include "apps/hapsim/run_output.h"
#include "scenarios/scenario.h"

namespace hapsim::cli {

namespace {

struct DemoOptions {
  std::string out = "runs/demo";
  std::optional<uint64_t> seed;
  std::vector<std::string> sets;
  bool quiet = false;
  bool force = false;
  RenderRunOptions render;
};

int runDemo(const DemoOptions& o) {
  std::vector<scenarios::Override> overrides;
  for (const std::string& s : o.sets) overrides.push_back(scenarios::parseOverride(s));
  scenarios::Scenario sc = scenarios::loadScenario(scenarioPath("demo.lua"), overrides, o.seed);
  return runAndWrite(sc, {o.out, o.render, o.quiet, o.force});
}

}  // namespace

void addDemoCommand(CLI::App& parent, Runner& run) {
  auto o = std::make_shared<DemoOptions>();
  auto* cmd = parent.add_subcommand(
      "demo",
      "The main job: run the default scenario (scenarios/demo.lua, HAP across the hills) into a "
      "run folder with final.png and report.html");
  cmd->add_option("--out", o->out, "Run folder to write")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Replaces the scenario's seed");
  cmd->add_option("--set", o->sets, "Override a scenario key, as hapsim run --set (repeatable)");
  cmd->add_flag("--quiet", o->quiet, "No progress output");
  cmd->add_flag("--force", o->force,
                "Write into a non-empty --out folder that hapsim did not write (no .hapsim mark)");
  addRenderOptions(*cmd, o->render);
  cmd->callback([o, &run] { run = [o] { return runDemo(*o); }; });
}

}  // namespace hapsim::cli
