#pragma once
// Runs a loaded scenario with progress output and writes its run folder: the part `hapsim run`,
// `hapsim demo` and `hapsim sweep` share.

#include <string>

#include "apps/hapsim/render_run.h"
#include "scenarios/scenario.h"

namespace hapsim::cli {

struct RunOutputOptions {
  std::string out_dir;
  RenderRunOptions render;  // final.png, frames, video, report.html (render_run.h)
  bool quiet = false;       // no progress output
};

/// Runs `sc`, writes the run folder, prints a one-line summary; returns the exit code (0 reached,
/// 1 another outcome). Progress goes to stderr: one updating line on a terminal, else a plain line
/// every 10 s of sim time.
int runAndWrite(scenarios::Scenario& sc, const RunOutputOptions& o);

}  // namespace hapsim::cli
