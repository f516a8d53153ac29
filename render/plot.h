#pragma once
// The report pages' building blocks (report.cpp): numbers, gnuplot SVG plots and the page frame,
// shared by every HTML report render/ writes.

#include <string>
#include <vector>

namespace hapsim::render {

/// `v` with up to `digits` significant digits ("NaN" when not finite).
std::string num(double v, int digits = 6);

/// Writes `content` to `path` through a temporary name and a rename.
void writeText(const std::string& path, const std::string& content);

/// A gnuplot data block: "$name << EOD" ... "EOD", one row per index of the columns.
std::string dataBlock(const std::string& name, const std::vector<std::vector<double>>& cols);

/// A gnuplot string literal.
std::string gnuplotQuote(const std::string& s);

/// Result of drawing one plot: the SVG file name (relative to the report) or why there is none.
struct Plot {
  std::string file;     ///< e.g. "plots/stability.svg"; empty when not drawn
  std::string message;  ///< why it is missing
};

/// Runs gnuplot on `body` (after a common preamble: SVG terminal, grid, key) writing
/// `dir`/`rel_svg`.
Plot runGnuplot(const std::string& dir, const std::string& rel_svg, const std::string& body);

/// The <img> for a plot, or the note saying why it is missing.
std::string plotHtml(const Plot& p, const std::string& alt);

/// A complete HTML page with the reports' style sheet.
std::string page(const std::string& title, const std::string& body);

}  // namespace hapsim::render
