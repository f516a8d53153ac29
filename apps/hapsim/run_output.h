#pragma once
// Runs a loaded scenario with progress output and writes its run folder: the part `hapsim run`,
// `hapsim demo` and `hapsim sweep` share.

#include <string>
#include <vector>

#include "apps/hapsim/render_run.h"
#include "scenarios/scenario.h"

namespace hapsim::cli {

struct RunOutputOptions {
  std::string out_dir;
  RenderRunOptions render;  // final.png, frames, video, report.html (render_run.h)
  bool quiet = false;       // no progress output
  bool force = false;       // write into a non-empty folder hapsim did not mark
};

/// Claims the run folder (output_folder.h: an InputError before any simulation when it may not be
/// written), runs `sc`, writes the folder with result.json last, prints a one-line summary;
/// returns the exit code (0 reached, 1 another outcome). A failure part way removes what it wrote.
/// Progress goes to stderr: one updating line on a terminal, else a plain line every 10 s of sim
/// time.
int runAndWrite(scenarios::Scenario& sc, const RunOutputOptions& o);

/// The overrides `--set KEY=VALUE ...` and `--planner NAME` ask for (`hapsim run`, `bench planner
/// --from-run`); an unknown planner name is an InputError naming the registered ones.
std::vector<scenarios::Override> commandLineOverrides(const std::vector<std::string>& sets,
                                                      const std::string& planner);

}  // namespace hapsim::cli
