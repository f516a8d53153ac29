#pragma once
// How a command file plugs into the hapsim CLI.
//
// Each command file defines one add*Command(parent, run) function. It declares its subcommand and
// options on `parent`, and in the subcommand's CLI11 callback sets `run` to the work to do. main()
// parses the command line, then calls `run` and turns its result and exceptions into exit codes
// (docs/cli.md): 0 success, 1 a run ended in another outcome, 2 bad input or usage, 3 internal
// error.

#include <CLI/CLI.hpp>
#include <functional>

namespace hapsim::cli {

/// The work of the parsed command; returns the exit code.
using Runner = std::function<int()>;

// Command registration, one per command file.
void addTiltCommand(CLI::App& parent, Runner& run);
void addDemoCommand(CLI::App& parent, Runner& run);
void addReportCommand(CLI::App& parent, Runner& run);
void addRunCommand(CLI::App& parent, Runner& run);
void addSweepCommand(CLI::App& parent, Runner& run);
void addBenchmarkCommand(CLI::App& parent, Runner& run);
void addValidateCommand(CLI::App& parent, Runner& run);
// `hapsim bench <what>`: each adds itself under the bench command.
void addBenchPhysicsCommand(CLI::App& bench, Runner& run);
void addBenchLoopCommand(CLI::App& bench, Runner& run);
void addBenchRenderCommand(CLI::App& bench, Runner& run);
void addBenchLidarCommand(CLI::App& bench, Runner& run);
void addBenchPlannerCommand(CLI::App& bench, Runner& run);
void addBenchOracleCommand(CLI::App& bench, Runner& run);
void addTerrainCommand(CLI::App& parent, Runner& run);

inline constexpr int kExitOk = 0;
inline constexpr int kExitOutcome = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternal = 3;

}  // namespace hapsim::cli
