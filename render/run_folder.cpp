#include "render/run_folder.h"

#include <algorithm>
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

std::string RunFolder::outcomeName() const { return outcome ? toString(*outcome) : "unknown"; }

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

int jsonDepth(const std::string& text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size() && deepest <= limit; ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

namespace {

// "" when `path` is a regular file of at most `max_bytes`, else why not
std::string whyNotReadable(const std::string& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return "missing";
  if (!fs::is_regular_file(st)) return "not a regular file";
  if (fs::file_size(path, ec) > max_bytes)
    return "larger than " + std::to_string(max_bytes >> 20) + " MB";
  return "";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RunFolderError(path + ": cannot open");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// a file of the folder that is there: a regular file of a sane size
bool present(const std::string& path) {
  const std::string why = whyNotReadable(path, std::uintmax_t(1) << 30);
  if (why == "missing") return false;
  if (!why.empty()) throw RunFolderError(path + ": " + why);
  return true;
}

}  // namespace

nlohmann::json readJsonFile(const std::string& path, std::uintmax_t max_bytes) {
  if (const std::string why = whyNotReadable(path, max_bytes); !why.empty())
    throw RunFolderError(path + ": " + why + " (expected a JSON file)");
  const std::string text = slurp(path);
  if (jsonDepth(text) > kMaxJsonDepth)
    throw RunFolderError(path + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                         " levels (expected a run's JSON)");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw RunFolderError(path + ": not valid JSON (" + e.what() + ")");
  }
}

RunFolder loadRunFolder(const std::string& dir, const nlohmann::json* result) {
  RunFolder r;
  r.dir = dir;
  const std::string result_path = dir + "/result.json";
  if (!fs::is_directory(dir)) throw RunFolderError(dir + ": not a run folder (no such directory)");
  if (result) {
    r.result = *result;
  } else {
    if (!fs::exists(result_path))
      throw RunFolderError(result_path + ": missing (expected a run folder with result.json)");
    r.result = readJsonFile(result_path);
  }
  if (!r.result.is_object()) throw RunFolderError(result_path + ": expected a JSON object");
  if (r.result.contains("outcome")) {
    const nlohmann::json& o = r.result["outcome"];
    Outcome parsed{};
    if (!o.is_string() || !parse(o.get<std::string>(), parsed) || !isRunOutcome(parsed))
      throw RunFolderError(result_path + ": outcome = " + o.dump() + ": expected one of " +
                           outcomeNames(true));
    r.outcome = parsed;
  }
  if (present(dir + "/trajectory.csv")) {
    r.trajectory = readCsv(dir + "/trajectory.csv");
    requireColumns(*r.trajectory, kTrajectoryColumns);
  }
  if (present(dir + "/planner.csv")) {
    r.planner = readCsv(dir + "/planner.csv");
    requireColumns(*r.planner, {"t", "tree_nodes", "planner_bytes"});
  }
  if (present(dir + "/events.jsonl")) {
    std::ifstream ev(dir + "/events.jsonl");
    std::string line;
    int n = 0;
    while (std::getline(ev, line)) {
      ++n;
      if (trim(line).empty()) continue;
      if (jsonDepth(line) > kMaxJsonDepth)
        throw RunFolderError(dir + "/events.jsonl:" + std::to_string(n) + ": nested deeper than " +
                             std::to_string(kMaxJsonDepth) + " levels");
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
