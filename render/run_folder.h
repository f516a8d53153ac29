#pragma once
// Reading a run folder (docs/cli.md, `hapsim run`): result.json, trajectory.csv, planner.csv,
// events.jsonl. Only result.json is required; the other files are optional (a physics-only demo has
// no planner).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/outcome.h"

namespace hapsim::render {

/// Bad or missing run-folder content; the message is one line naming file[:line], the value and
/// what was expected. The CLI maps it to exit code 2.
class RunFolderError : public std::runtime_error {
 public:
  explicit RunFolderError(const std::string& message) : std::runtime_error(message) {}
};

/// A numeric CSV table with a header line.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  /// Index of column `name`, or -1.
  int find(const std::string& name) const;
  /// The values of column `name`; throws RunFolderError naming `source` when it is missing.
  std::vector<double> column(const std::string& name) const;
  std::string source;  ///< file it came from
};

/// Reads a CSV of numbers with a header line. Throws RunFolderError naming path:line on a row
/// with the wrong field count or a field that is not a number.
Table readCsv(const std::string& path);

/// The trajectory.csv columns (docs/cli.md); roll, pitch, yaw are in degrees.
inline const std::vector<std::string> kTrajectoryColumns = {"t",     "x",   "y", "z",     "roll",
                                                            "pitch", "yaw", "v", "omega", "ltr"};
/// The planner.csv columns (docs/cli.md).
inline const std::vector<std::string> kPlannerColumns = {
    "t",           "tree_nodes", "tree_nodes_created", "graph_vertices",
    "graph_edges", "hazards",    "planner_bytes",      "tick_ms"};

/// What a run folder holds.
struct RunFolder {
  std::string dir;
  nlohmann::json result;               ///< result.json
  std::optional<Outcome> outcome;      ///< result.outcome; none when result.json has none
  std::optional<Table> trajectory;     ///< trajectory.csv, when present
  std::optional<Table> planner;        ///< planner.csv, when present
  std::vector<nlohmann::json> events;  ///< events.jsonl lines, when present
  bool has_final_png = false;

  std::string scenario() const;     ///< result.scenario or the folder name
  std::string outcomeName() const;  ///< result.outcome or "unknown"
  /// The planner mode ("hap", "full_tree", …): result.params.mode, result.params.planner.mode,
  /// result.mode, else "".
  std::string mode() const;
  double number(const std::string& key,
                double fallback = NAN) const;  ///< a top-level number of result.json
};

/// Loads `dir`; throws RunFolderError when result.json is missing or malformed (an outcome that is
/// not one of core/outcome.h's names included), or a present CSV lacks a required column. With
/// `result`, that is result.json and the file is not read (a run writes its result.json last, after
/// its report).
RunFolder loadRunFolder(const std::string& dir, const nlohmann::json* result = nullptr);

/// Reads a JSON file of at most `max_bytes` nested at most kMaxJsonDepth deep; throws
/// RunFolderError naming the file for anything else (not a regular file, too large, too deep,
/// not JSON). A FIFO or a device is never opened.
nlohmann::json readJsonFile(const std::string& path, std::uintmax_t max_bytes = 64u << 20);
/// The deepest nesting of arrays and objects readJsonFile accepts.
constexpr int kMaxJsonDepth = 128;
/// The nesting depth of the JSON text `text` (brackets outside strings); stops counting past
/// `limit`.
int jsonDepth(const std::string& text, int limit = kMaxJsonDepth);

}  // namespace hapsim::render
