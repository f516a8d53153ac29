#pragma once
// The HTML report of a run folder, and the comparison report of several.
//
// Self-contained folders: report.html refers only to files beside it (final.png, plots/*.svg).
// Plots are drawn by gnuplot (Debian's gnuplot-nox, run as a program writing SVG); without it the
// report says so where each plot would be. No EGL needed.

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hapsim::render {

/// True when the gnuplot program is on PATH.
bool gnuplotAvailable();

/// Tip limits drawn on the roll/pitch/LTR plot (deg; NaN leaves a line out). The caller knows
/// them (the monitor's rule and the vehicle's statics); render/ does not see engine/.
struct ReportLimits {
  double roll_limit_deg = NAN;   ///< monitor: |roll| beyond this (held) is a tip
  double pitch_limit_deg = NAN;  ///< monitor: |pitch| beyond this (held) is a tip
  double static_tip_deg = NAN;   ///< analytic lateral tip angle atan(lever / com height)
  double pitch_over_deg = NAN;   ///< analytic nose-up pitch-over angle
  double ltr_limit = 1.0;        ///< |LTR| = 1: one side's wheels carry no load
};

/// Writes `dir`/report.html and `dir`/plots/*.svg from the run folder: outcome and metrics table
/// (result.json), final.png when present, planner nodes/bytes vs time (planner.csv), roll /
/// pitch / LTR vs time with the tip limits, elevation profile and speed along the path
/// (trajectory.csv), and the events. `note` is shown under the image (e.g. why there is none).
/// With `result`, that is the run's result.json (not yet written). Returns the report's path.
/// Throws RunFolderError on bad run-folder content.
std::string writeRunReport(const std::string& dir, const ReportLimits& limits = {},
                           const std::string& note = "", const nlohmann::json* result = nullptr);

/// Writes `out_dir`/report.html comparing `dirs`: planner memory and live-node curves, mean ± sd
/// over the runs of each mode (HAP vs Full Tree, the paper's Fig. 6), a success table per
/// scenario and mode (Fig. 7), and a grid of final images (copied beside the report).
/// Returns the report's path. Throws RunFolderError on bad run-folder content.
std::string writeComparisonReport(const std::vector<std::string>& dirs, const std::string& out_dir);

/// Escapes &, <, >, " and ' for HTML text and attributes.
std::string htmlEscape(const std::string& s);

}  // namespace hapsim::render
