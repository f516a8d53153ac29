// hapsim: the command-line entry point. Parses, dispatches, maps errors to exit codes.

#include <cstdio>
#include <exception>
#include <iostream>
#include <lua.hpp>
#include <string>
#include <system_error>

#include "apps/hapsim/commands.h"
#include "apps/hapsim/process.h"
#include "core/input_error.h"
#include "engine/version.h"
#include "render/egl_context.h"

namespace {

// `hapsim --version`: one "name version" line each for hapsim, the libraries a run's results
// depend on (result.json's provenance) and the EGL/GL stack the pictures come from
std::string versionText() {
  auto lines = hapsim::provenance();
  lines.emplace_back("lua", LUA_VERSION_MAJOR "." LUA_VERSION_MINOR "." LUA_VERSION_RELEASE);
  for (auto& kv : hapsim::render::glStackVersions()) lines.push_back(std::move(kv));
  std::string text;
  for (const auto& [name, version] : lines) text += name + " " + version + "\n";
  text.pop_back();  // CLI11 ends the text with a newline
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hapsim::cli;
  endWithParent();  // a run a sweep started goes when the sweep does
  // before any thread: frames make their EGL context on a thread of their own
  hapsim::render::setMesaDefaults();
  CLI::App app{
      "hapsim: History-Aware Planner simulator for mapless navigation on uneven terrain.\n"
      "Exit codes: 0 success, 1 a run ended in another outcome, 2 bad input, "
      "3 internal error or output that could not be written."};
  app.require_subcommand(1);
  app.set_version_flag("--version", versionText);

  Runner run;
  addRunCommand(app, run);
  addSweepCommand(app, run);
  addBenchmarkCommand(app, run);
  addValidateCommand(app, run);
  addDemoCommand(app, run);
  addReportCommand(app, run);
  addTiltCommand(app, run);
  addTerrainCommand(app, run);
  auto* bench = app.add_subcommand("bench", "Side-by-side benchmarks that print JSON with ratios");
  bench->require_subcommand(1);
  addBenchPhysicsCommand(*bench, run);
  addBenchLoopCommand(*bench, run);
  addBenchRenderCommand(*bench, run);
  addBenchLidarCommand(*bench, run);
  addBenchPlannerCommand(*bench, run);
  addBenchOracleCommand(*bench, run);

  // name an unknown command (CLI11 would only say "a subcommand is required")
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "hapsim: unknown command '" << argv[1] << "' (expected one of: " << names
                << ")\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "hapsim: " << e.what() << " (see hapsim --help)\n";
    return kExitBadInput;
  }
  if (!run) return kExitOk;
  try {
    return run();
  } catch (const hapsim::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::system_error& e) {  // a file that could not be written (WriteError, PNGs)
    std::cerr << "hapsim: " << e.what() << "\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "hapsim: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}
