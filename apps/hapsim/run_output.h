#pragma once
// Runs a loaded scenario with progress output and writes its run folder: the part `hapsim run`,
// `hapsim demo` and `hapsim sweep` share.

#include <string>

#include "scenarios/scenario.h"

namespace hapsim::cli {

struct RunOutputOptions {
  std::string out_dir;
  bool render = true;  // final.png, frames, report.html (when the renderer is available)
  bool quiet = false;  // no progress output
  bool tty = false;    // progress as one updating line (else a plain line every 10 s of sim time)
};

/// Runs `sc`, writes the run folder, prints a one-line summary; returns the exit code (0 reached,
/// 1 another outcome).
int runAndWrite(scenarios::Scenario& sc, const RunOutputOptions& o);

}  // namespace hapsim::cli
