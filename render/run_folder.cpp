#include "render/run_folder.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hapsim::render {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> splitComma(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string f;
  while (std::getline(in, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

void requireColumns(const Table& t, const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (t.find(n) < 0) throw RunFolderError(t.source + ":1: missing column '" + n + "'");
}

}  // namespace

int Table::find(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> Table::column(const std::string& name) const {
  const int c = find(name);
  if (c < 0) throw RunFolderError(source + ":1: missing column '" + name + "'");
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[c]);
  return out;
}

Table readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RunFolderError(path + ": cannot open");
  Table t;
  t.source = path;
  std::string line;
  if (!std::getline(in, line))
    throw RunFolderError(path + ":1: empty file (expected a header line)");
  for (auto& c : splitComma(trim(line))) t.columns.push_back(trim(c));
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    line = trim(line);
    if (line.empty()) continue;
    const auto fields = splitComma(line);
    if (fields.size() != t.columns.size())
      throw RunFolderError(path + ":" + std::to_string(n) + ": " + std::to_string(fields.size()) +
                           " fields (expected " + std::to_string(t.columns.size()) + ")");
    std::vector<double> row;
    row.reserve(fields.size());
    for (size_t i = 0; i < fields.size(); ++i) {
      const std::string f = trim(fields[i]);
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size())
        throw RunFolderError(path + ":" + std::to_string(n) + ": " + t.columns[i] + " = '" + f +
                             "' (expected a number)");
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string RunFolder::scenario() const {
  if (result.contains("scenario") && result["scenario"].is_string()) return result["scenario"];
  return fs::path(dir).filename().string();
}

std::string RunFolder::outcome() const {
  if (result.contains("outcome") && result["outcome"].is_string()) return result["outcome"];
  return "unknown";
}

std::string RunFolder::mode() const {
  auto str = [](const nlohmann::json& j, const char* key) -> std::string {
    return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
  };
  if (result.contains("params")) {
    const auto& p = result["params"];
    if (auto m = str(p, "mode"); !m.empty()) return m;
    if (p.is_object() && p.contains("planner"))
      if (auto m = str(p["planner"], "mode"); !m.empty()) return m;
  }
  return str(result, "mode");
}

double RunFolder::number(const std::string& key, double fallback) const {
  if (result.contains(key) && result[key].is_number()) return result[key].get<double>();
  return fallback;
}

RunFolder loadRunFolder(const std::string& dir) {
  RunFolder r;
  r.dir = dir;
  const std::string result_path = dir + "/result.json";
  if (!fs::is_directory(dir)) throw RunFolderError(dir + ": not a run folder (no such directory)");
  std::ifstream in(result_path);
  if (!in) throw RunFolderError(result_path + ": missing (expected a run folder with result.json)");
  try {
    r.result = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw RunFolderError(result_path + ": not valid JSON (" + e.what() + ")");
  }
  if (!r.result.is_object()) throw RunFolderError(result_path + ": expected a JSON object");
  if (fs::exists(dir + "/trajectory.csv")) {
    r.trajectory = readCsv(dir + "/trajectory.csv");
    requireColumns(*r.trajectory, kTrajectoryColumns);
  }
  if (fs::exists(dir + "/planner.csv")) {
    r.planner = readCsv(dir + "/planner.csv");
    requireColumns(*r.planner, {"t", "tree_nodes", "planner_bytes"});
  }
  if (std::ifstream ev(dir + "/events.jsonl"); ev) {
    std::string line;
    int n = 0;
    while (std::getline(ev, line)) {
      ++n;
      if (trim(line).empty()) continue;
      try {
        r.events.push_back(nlohmann::json::parse(line));
      } catch (const nlohmann::json::parse_error&) {
        throw RunFolderError(dir + "/events.jsonl:" + std::to_string(n) + ": not valid JSON");
      }
    }
  }
  r.has_final_png = fs::exists(dir + "/final.png");
  return r;
}

}  // namespace hapsim::render
