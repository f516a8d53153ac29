#include "render/report.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/outcome.h"
#include "core/process.h"
#include "render/output.h"
#include "render/plot.h"
#include "render/run_folder.h"

namespace hapsim::render {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGnuplotMissing =
    "Plot missing: the gnuplot program is not installed (apt-get install gnuplot-nox).";
constexpr int kPlotWidth = 860, kPlotHeight = 340;  // SVG size (px)
constexpr double kBandStepFraction =
    1.0 / 200;  // comparison curves: ~200 samples over the longest run
constexpr size_t kMaxEventsShown = 200;
// result.json keys in the order docs/cli.md lists them
constexpr const char* kMetricOrder[] = {"scenario",
                                        "seed",
                                        "outcome",
                                        "outcome_reason",
                                        "sim_time_s",
                                        "wall_time_s",
                                        "rtf",
                                        "path_length_m",
                                        "max_roll_deg",
                                        "max_pitch_deg",
                                        "max_abs_ltr",
                                        "subgoals",
                                        "tree_nodes_peak",
                                        "tree_nodes_created",
                                        "graph_vertices",
                                        "graph_edges",
                                        "hazards",
                                        "planner_bytes_peak",
                                        "planner_tick_ms_p50",
                                        "planner_tick_ms_p99",
                                        "trajectory_hash"};
constexpr double kBytesPerKiB = 1024;
constexpr double kLtrHeadroom = 1.3;  // LTR axis spans ±1.3 so the ±1 lines are inside

// one colour per planner mode / series, the same in every plot
constexpr const char* kSeriesColors[] = {"#1f77b4", "#d62728", "#2ca02c",
                                         "#9467bd", "#ff7f0e", "#17becf"};

// An event's fields after its time and type, for a reader: "at (-14.7, 10.64), kind local,
// value 22.83" (the raw line, with its 17-digit numbers, is in events.jsonl).
std::string eventDetails(const nlohmann::json& e) {
  std::string s;
  const auto add = [&](const std::string& part) { s += (s.empty() ? "" : ", ") + part; };
  const bool xy = e.contains("x") && e.contains("y") && e["x"].is_number() && e["y"].is_number();
  if (xy) add("at (" + num(e["x"].get<double>(), 4) + ", " + num(e["y"].get<double>(), 4) + ")");
  for (const auto& [key, v] : e.items()) {
    if (key == "t" || key == "type" || key == "event" || (xy && (key == "x" || key == "y")))
      continue;
    add(key + " " +
        (v.is_number()   ? num(v.get<double>(), 4)
         : v.is_string() ? v.get<std::string>()
                         : v.dump()));
  }
  return s;
}

}  // namespace

std::string num(double v, int digits) {
  if (!std::isfinite(v)) return "NaN";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

void writeText(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.close();
    if (!out) {
      const int err = errno;
      fs::remove(tmp);
      throw std::system_error(err, std::generic_category(), "cannot write " + path);
    }
  }
  fs::rename(tmp, path);
}

namespace {

std::string readTail(const std::string& path, size_t max_chars) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_chars) s = s.substr(s.size() - max_chars);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

}  // namespace

std::string dataBlock(const std::string& name, const std::vector<std::vector<double>>& cols) {
  std::string s = "$" + name + " << EOD\n";
  const size_t n = cols.empty() ? 0 : cols[0].size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t c = 0; c < cols.size(); ++c) {
      if (c) s += ' ';
      s += num(cols[c][i]);
    }
    s += "\n";
  }
  return s + "EOD\n";
}

std::string gnuplotQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

Plot runGnuplot(const std::string& dir, const std::string& rel_svg, const std::string& body) {
  const std::string gnuplot = findProgram("gnuplot");
  if (gnuplot.empty()) return {"", kGnuplotMissing};
  const fs::path svg = fs::path(dir) / rel_svg;
  fs::create_directories(svg.parent_path());
  const std::string script = svg.string() + ".gp", log = svg.string() + ".log";
  std::string pre = "set terminal svg size " + std::to_string(kPlotWidth) + "," +
                    std::to_string(kPlotHeight) +
                    " dynamic noenhanced font 'DejaVu Sans,12' background '#ffffff'\n";
  pre += "set output " + gnuplotQuote(svg.string() + ".tmp") + "\n";
  pre +=
      "set grid lc rgb '#dddddd'\nset key outside top center horizontal\nset border lc rgb "
      "'#444444'\n";
  writeText(script, pre + body + "unset output\n");
  ChildStreams streams;
  streams.stdout_path = "/dev/null";
  streams.stderr_path = log;
  const pid_t pid = spawnProcess({gnuplot, script}, streams);
  if (pid < 0) return {"", "Plot missing: cannot start " + gnuplot + "."};
  const bool ok = waitProcess(pid).success() && fs::exists(svg.string() + ".tmp");
  const std::string err = readTail(log, 300);
  fs::remove(script);
  fs::remove(log);
  if (!ok) {
    fs::remove(svg.string() + ".tmp");
    return {"", "Plot missing: gnuplot failed: " + (err.empty() ? std::string("no message") : err)};
  }
  fs::rename(svg.string() + ".tmp", svg);
  return {rel_svg, ""};
}

std::string plotHtml(const Plot& p, const std::string& alt) {
  if (p.file.empty()) return "<p class=\"missing\">" + htmlEscape(p.message) + "</p>\n";
  return "<img class=\"plot\" src=\"" + htmlEscape(p.file) + "\" alt=\"" + htmlEscape(alt) +
         "\">\n";
}

namespace {

// plot elements for a limit at ±y: a dashed line each side, one key entry
std::string limitLines(double y, const std::string& axes, const std::string& color,
                       const std::string& title) {
  if (!std::isfinite(y)) return "";
  const std::string style = " axes " + axes + " with lines dt 2 lw 1.3 lc rgb '" + color + "'";
  return ", " + num(y) + style + " title " + gnuplotQuote(title) + ", " + num(-y) + style +
         " notitle";
}

// --- one run ---

Plot plannerPlot(const RunFolder& run) {
  if (!run.planner || run.planner->rows.empty())
    return {"",
            "No planner.csv in this run folder (a physics-only run has no planner), so no planner "
            "curves."};
  const Table& p = *run.planner;
  std::vector<double> kib = p.column("planner_bytes");
  for (double& b : kib) b /= kBytesPerKiB;
  std::string body = dataBlock("d", {p.column("t"), p.column("tree_nodes"), kib});
  body +=
      "set xlabel 'sim time (s)'\nset ylabel 'live tree nodes'\nset y2label 'planner memory "
      "(KiB)'\n"
      "set ytics nomirror\nset y2tics\nset yrange [0:*]\nset y2range [0:*]\n";
  body +=
      "plot $d using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'live tree nodes', "
      "$d using 1:3 axes x1y2 with lines lw 2 lc rgb '#d62728' title 'planner bytes (KiB)'\n";
  return runGnuplot(run.dir, "plots/planner.svg", body);
}

Plot stabilityPlot(const RunFolder& run, const ReportLimits& lim) {
  if (!run.trajectory || run.trajectory->rows.empty())
    return {"", "No trajectory.csv in this run folder."};
  const Table& t = *run.trajectory;
  std::string body =
      dataBlock("d", {t.column("t"), t.column("roll"), t.column("pitch"), t.column("ltr")});
  body +=
      "set xlabel 'sim time (s)'\nset ylabel 'angle (deg)'\nset y2label 'LTR'\nset ytics "
      "nomirror\nset y2tics\n";
  // keep the limits in view
  double amax = 10;
  for (const char* c : {"roll", "pitch"})
    for (double v : t.column(c)) amax = std::max(amax, std::abs(v));
  for (double l : {lim.roll_limit_deg, lim.pitch_limit_deg, lim.static_tip_deg})
    if (std::isfinite(l)) amax = std::max(amax, l);
  body += "set yrange [" + num(-1.1 * amax) + ":" + num(1.1 * amax) + "]\n";
  body += "set y2range [" + num(-kLtrHeadroom * lim.ltr_limit) + ":" +
          num(kLtrHeadroom * lim.ltr_limit) + "]\n";
  body += "set samples 2\n";  // the limit lines are constants
  std::string limits =
      limitLines(lim.roll_limit_deg, "x1y1", "#d62728",
                 std::abs(lim.pitch_limit_deg - lim.roll_limit_deg) < 1e-9
                     ? "monitor tip limit ±" + num(lim.roll_limit_deg, 3) + " deg (roll, pitch)"
                     : "monitor roll limit ±" + num(lim.roll_limit_deg, 3) + " deg");
  if (std::abs(lim.pitch_limit_deg - lim.roll_limit_deg) >= 1e-9)
    limits += limitLines(lim.pitch_limit_deg, "x1y1", "#ff7f0e",
                         "monitor pitch limit ±" + num(lim.pitch_limit_deg, 3) + " deg");
  limits += limitLines(lim.static_tip_deg, "x1y1", "#9467bd",
                       "static tip angle ±" + num(lim.static_tip_deg, 3) + " deg");
  limits += limitLines(lim.ltr_limit, "x1y2", "#7f7f7f",
                       "|LTR| = " + num(lim.ltr_limit, 3) + " (wheel lift)");
  body +=
      "plot $d using 1:2 with lines lw 1.6 lc rgb '#1f77b4' title 'roll (deg)', "
      "$d using 1:3 with lines lw 1.6 lc rgb '#2ca02c' title 'pitch (deg)', "
      "$d using 1:4 axes x1y2 with lines lw 1.0 lc rgb '#444444' title 'LTR'" +
      limits + "\n";
  return runGnuplot(run.dir, "plots/stability.svg", body);
}

Plot profilePlot(const RunFolder& run) {
  if (!run.trajectory || run.trajectory->rows.empty())
    return {"", "No trajectory.csv in this run folder."};
  const Table& t = *run.trajectory;
  const auto x = t.column("x"), y = t.column("y");
  std::vector<double> s(x.size(), 0.0);
  for (size_t i = 1; i < x.size(); ++i)
    s[i] = s[i - 1] + std::hypot(x[i] - x[i - 1], y[i] - y[i - 1]);
  std::string body = dataBlock("d", {s, t.column("z"), t.column("v")});
  body +=
      "set xlabel 'distance along the path (m)'\nset ylabel 'elevation z (m)'\nset y2label 'speed "
      "(m/s)'\n"
      "set ytics nomirror\nset y2tics\n";
  body +=
      "plot $d using 1:2 with lines lw 2 lc rgb '#8c564b' title 'elevation (m)', "
      "$d using 1:3 axes x1y2 with lines lw 1.4 lc rgb '#1f77b4' title 'speed (m/s)'\n";
  return runGnuplot(run.dir, "plots/profile.svg", body);
}

std::string valueHtml(const nlohmann::json& v) {
  if (v.is_number_float()) return num(v.get<double>());
  if (v.is_string()) return htmlEscape(v.get<std::string>());
  return htmlEscape(v.dump());
}

constexpr const char* kCss =
    R"(body{font-family:'DejaVu Sans',sans-serif;margin:24px;color:#222;max-width:1100px}
h1{font-size:22px;margin-bottom:4px}h2{font-size:17px;border-bottom:1px solid #ccc;padding-bottom:3px;margin-top:28px}
table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}
th{background:#f2f2f2}td.n{text-align:right;font-family:'DejaVu Sans Mono',monospace}
.outcome{font-size:20px;font-weight:bold}.reached{color:#1a7f37}.other{color:#c62828}
.missing{color:#8a6d00;background:#fff8e1;padding:6px 10px;border:1px solid #f0d890}
img.final{max-width:100%;border:1px solid #999}img.plot{max-width:100%}
.grid{display:flex;flex-wrap:wrap;gap:12px}.grid figure{margin:0;width:320px}.grid img{width:320px;border:1px solid #999}
figcaption{font-size:12px}pre{font-size:12px;background:#f7f7f7;padding:8px;overflow-x:auto}
)";

}  // namespace

std::string page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         htmlEscape(title) + "</title>\n<style>\n" + kCss + "</style>\n</head>\n<body>\n" + body +
         "</body>\n</html>\n";
}

namespace {

// the CSS class of an outcome: reached in green, everything else (or none) in red
std::string outcomeClass(const std::optional<Outcome>& o) {
  return o == Outcome::reached ? "reached" : "other";
}

// --- several runs ---

struct Band {
  std::vector<double> t, mean, sd, n;
};

// mean ± sd over the runs that cover each time (sample-and-hold between rows)
Band band(const std::vector<const Table*>& tables, const std::string& col, double scale) {
  Band b;
  double t_end = 0, dt = INFINITY;
  for (const Table* t : tables) {
    const auto ts = t->column("t");
    if (ts.empty()) continue;
    t_end = std::max(t_end, ts.back());
    for (size_t i = 1; i < ts.size(); ++i)
      if (ts[i] > ts[i - 1]) dt = std::min(dt, ts[i] - ts[i - 1]);
  }
  if (t_end <= 0) return b;
  const double step = std::max(std::isfinite(dt) ? dt : t_end, t_end * kBandStepFraction);
  for (double t = 0; t <= t_end + 1e-9; t += step) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const Table* tab : tables) {
      const auto ts = tab->column("t");
      if (ts.empty() || t > ts.back() + 1e-9) continue;
      const auto vs = tab->column(col);
      const size_t i =
          static_cast<size_t>(std::upper_bound(ts.begin(), ts.end(), t + 1e-9) - ts.begin());
      const double v = (i == 0 ? vs[0] : vs[i - 1]) * scale;
      sum += v, sum2 += v * v, ++n;
    }
    if (n == 0) continue;
    const double mean = sum / n;
    const double var = n > 1 ? std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) : 0.0;
    b.t.push_back(t), b.mean.push_back(mean), b.sd.push_back(std::sqrt(var)), b.n.push_back(n);
  }
  return b;
}

Plot bandPlot(const std::string& dir, const std::string& rel,
              const std::map<std::string, std::vector<const Table*>>& groups,
              const std::string& col, double scale, const std::string& ylabel) {
  std::string data, plot;
  int k = 0;
  for (const auto& [mode, tables] : groups) {
    const Band b = band(tables, col, scale);
    if (b.t.empty()) continue;
    std::vector<double> lo(b.mean.size()), hi(b.mean.size());
    for (size_t i = 0; i < b.mean.size(); ++i)
      lo[i] = b.mean[i] - b.sd[i], hi[i] = b.mean[i] + b.sd[i];
    const std::string name = std::string("g") + char('a' + k % 26) + std::to_string(k);
    data += dataBlock(name, {b.t, b.mean, lo, hi});
    const std::string color = kSeriesColors[k % std::size(kSeriesColors)];
    plot += std::string(plot.empty() ? "plot " : ", ") + "$" + name +
            " using 1:3:4 with filledcurves fs transparent solid 0.2 noborder lc rgb '" + color +
            "' notitle, $" + name + " using 1:2 with lines lw 2 lc rgb '" + color + "' title " +
            gnuplotQuote(mode + " (mean ± sd, " + std::to_string(tables.size()) + " runs)");
    ++k;
  }
  if (plot.empty())
    return {"", "No planner.csv in any of these run folders, so no planner curves."};
  const std::string body = data + "set xlabel 'sim time (s)'\nset ylabel " + gnuplotQuote(ylabel) +
                           "\nset yrange [0:*]\n" + plot + "\n";
  return runGnuplot(dir, rel, body);
}

}  // namespace

std::string htmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool gnuplotAvailable() { return !findProgram("gnuplot").empty(); }

std::string writeRunReport(const std::string& dir, const ReportLimits& limits,
                           const std::string& note, const nlohmann::json* result) {
  const RunFolder run = loadRunFolder(dir, result);
  const std::string outcome = run.outcomeName();
  std::string h;
  h += "<h1>" + htmlEscape(run.scenario()) + "</h1>\n";
  h += "<section id=\"outcome\"><h2>Outcome</h2>\n<p class=\"outcome " + outcomeClass(run.outcome) +
       "\">" + htmlEscape(outcome) + "</p>\n";
  if (run.result.contains("outcome_reason") && run.result["outcome_reason"].is_string())
    h += "<p>" + htmlEscape(run.result["outcome_reason"].get<std::string>()) + "</p>\n";
  h += "</section>\n";

  h +=
      "<section id=\"metrics\"><h2>Metrics</h2>\n<table>\n<tr><th>metric</th><th>value</th></tr>\n";
  // that order first, then anything else the run wrote
  std::vector<std::string> keys(std::begin(kMetricOrder), std::end(kMetricOrder));
  for (const auto& [key, value] : run.result.items())
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  for (const std::string& key : keys) {
    if (!run.result.contains(key)) continue;
    const nlohmann::json& value = run.result[key];
    if (key == "params" || value.is_object() || value.is_array()) continue;
    h += "<tr><td>" + htmlEscape(key) + "</td><td" + (value.is_number() ? " class=\"n\"" : "") +
         ">" + valueHtml(value) + "</td></tr>\n";
  }
  h += "</table>\n";
  if (run.result.contains("params"))
    h += "<details><summary>parameters</summary><pre>" + htmlEscape(run.result["params"].dump(2)) +
         "</pre></details>\n";
  h += "</section>\n";

  h += "<section id=\"picture\"><h2>Top-down picture</h2>\n";
  if (run.has_final_png)
    h += "<img class=\"final\" src=\"final.png\" alt=\"final top-down picture\">\n";
  else
    h += "<p class=\"missing\">" +
         htmlEscape(note.empty() ? "No final.png in this run folder." : note) + "</p>\n";
  if (fs::exists(dir + "/video.mp4")) h += "<p><a href=\"video.mp4\">video.mp4</a></p>\n";
  h += "</section>\n";

  h += "<section id=\"planner\"><h2>Planner: live nodes and memory</h2>\n" +
       plotHtml(plannerPlot(run), "planner live nodes and bytes vs time") + "</section>\n";
  h += "<section id=\"stability\"><h2>Roll, pitch and LTR</h2>\n" +
       plotHtml(stabilityPlot(run, limits), "roll, pitch and LTR vs time with the tip limits") +
       "</section>\n";
  h += "<section id=\"profile\"><h2>Elevation profile and speed</h2>\n" +
       plotHtml(profilePlot(run), "elevation and speed along the path") + "</section>\n";

  h += "<section id=\"events\"><h2>Events</h2>\n";
  if (run.events.empty()) {
    h += "<p>No events.jsonl in this run folder.</p>\n";
  } else {
    h += "<table>\n<tr><th>t (s)</th><th>event</th><th>details</th></tr>\n";
    for (size_t i = 0; i < run.events.size() && i < kMaxEventsShown; ++i) {
      const auto& e = run.events[i];
      const std::string t = e.contains("t") && e["t"].is_number() ? num(e["t"].get<double>()) : "";
      const std::string kind =
          e.contains("event") && e["event"].is_string() ? e["event"].get<std::string>()
          : e.contains("type") && e["type"].is_string() ? e["type"].get<std::string>()
                                                        : "";
      h += "<tr><td class=\"n\">" + t + "</td><td>" + htmlEscape(kind) + "</td><td>" +
           htmlEscape(eventDetails(e)) + "</td></tr>\n";
    }
    h += "</table>\n";
    if (run.events.size() > kMaxEventsShown)
      h += "<p>… " + std::to_string(run.events.size() - kMaxEventsShown) +
           " more in events.jsonl</p>\n";
  }
  h += "</section>\n";
  const std::string path = dir + "/report.html";
  writeText(path, page(run.scenario() + " — hapsim report", h));
  return path;
}

std::string writeComparisonReport(const std::vector<std::string>& dirs,
                                  const std::string& out_dir) {
  std::vector<RunFolder> runs;
  for (const auto& d : dirs) runs.push_back(loadRunFolder(d));
  fs::create_directories(out_dir);

  // Fig. 6: planner memory and live nodes, mean ± sd per mode
  std::map<std::string, std::vector<const Table*>> groups;
  for (const auto& r : runs)
    if (r.planner && !r.planner->rows.empty())
      groups[r.mode().empty() ? "runs" : r.mode()].push_back(&*r.planner);
  std::string h = "<h1>hapsim comparison: " + std::to_string(runs.size()) + " runs</h1>\n";
  h += "<section id=\"memory\"><h2>Planner memory and live nodes (mean ± sd per mode)</h2>\n";
  h += plotHtml(bandPlot(out_dir, "plots/memory.svg", groups, "planner_bytes", 1.0 / kBytesPerKiB,
                         "planner memory (KiB)"),
                "planner memory vs time, mean and sd band per mode");
  h += plotHtml(bandPlot(out_dir, "plots/nodes.svg", groups, "tree_nodes", 1.0, "live tree nodes"),
                "live tree nodes vs time, mean and sd band per mode");
  h += "</section>\n";

  // Fig. 7: success per scenario and mode
  struct Tally {
    int runs = 0, reached = 0;
    std::map<std::string, int> other;
    double path_sum = 0, time_sum = 0;
  };
  std::map<std::pair<std::string, std::string>, Tally> tally;
  for (const auto& r : runs) {
    Tally& t = tally[{r.scenario(), r.mode()}];
    t.runs++;
    if (r.outcome == Outcome::reached) {
      t.reached++;
      t.path_sum += r.number("path_length_m", 0);
      t.time_sum += r.number("sim_time_s", 0);
    } else {
      t.other[r.outcomeName()]++;
    }
  }
  h += "<section "
       "id=\"success\"><h2>Success</h2>\n<table>\n<tr><th>scenario</th><th>mode</th><th>runs</th>"
       "<th>reached</th><th>success</th><th>mean path (m), reached</th><th>mean time (s), "
       "reached</th>"
       "<th>other outcomes</th></tr>\n";
  for (const auto& [key, t] : tally) {
    std::string other;
    for (const auto& [o, n] : t.other)
      other += (other.empty() ? "" : ", ") + o + " " + std::to_string(n);
    h += "<tr><td>" + htmlEscape(key.first) + "</td><td>" +
         htmlEscape(key.second.empty() ? "-" : key.second) + "</td><td class=\"n\">" +
         std::to_string(t.runs) + "</td><td class=\"n\">" + std::to_string(t.reached) +
         "</td><td class=\"n\">" + num(100.0 * t.reached / t.runs, 3) + " %</td><td class=\"n\">" +
         (t.reached ? num(t.path_sum / t.reached, 4) : "-") + "</td><td class=\"n\">" +
         (t.reached ? num(t.time_sum / t.reached, 4) : "-") + "</td><td>" + htmlEscape(other) +
         "</td></tr>\n";
  }
  h += "</table>\n</section>\n";

  // the runs: final images in a grid (copied beside the report) and links to their reports
  h += "<section id=\"images\"><h2>Final pictures</h2>\n<div class=\"grid\">\n";
  fs::create_directories(out_dir + "/images");
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunFolder& r = runs[i];
    const std::string seed = r.result.contains("seed") ? r.result["seed"].dump() : "-";
    const std::string caption = r.scenario() + (r.mode().empty() ? "" : " · " + r.mode()) +
                                " · seed " + seed + " · " + r.outcomeName();
    h += "<figure>";
    if (r.has_final_png) {
      char name[48];  // room for any size_t: gcc checks it under -Wformat-truncation
      std::snprintf(name, sizeof name, "images/run%03zu.png", i);
      fs::copy_file(r.dir + "/final.png", out_dir + "/" + name,
                    fs::copy_options::overwrite_existing);
      h += "<img src=\"" + std::string(name) + "\" alt=\"" + htmlEscape(caption) + "\">";
    } else {
      h += "<p class=\"missing\">no final.png</p>";
    }
    h += "<figcaption>" + htmlEscape(caption) + "</figcaption></figure>\n";
  }
  h += "</div>\n</section>\n";
  h += "<section "
       "id=\"runs\"><h2>Runs</h2>\n<table>\n<tr><th>#</th><th>folder</th><th>scenario</"
       "th><th>mode</th>"
       "<th>outcome</th><th>sim time (s)</th><th>path (m)</th><th>peak nodes</th><th>peak "
       "bytes</th></tr>\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunFolder& r = runs[i];
    const std::string rel =
        fs::relative(fs::absolute(r.dir) / "report.html", fs::absolute(out_dir)).string();
    h += "<tr><td class=\"n\">" + std::to_string(i) + "</td><td><a href=\"" + htmlEscape(rel) +
         "\">" + htmlEscape(r.dir) + "</a></td><td>" + htmlEscape(r.scenario()) + "</td><td>" +
         htmlEscape(r.mode()) + "</td><td class=\"" + outcomeClass(r.outcome) + "\">" +
         htmlEscape(r.outcomeName()) + "</td><td class=\"n\">" + num(r.number("sim_time_s"), 4) +
         "</td><td class=\"n\">" + num(r.number("path_length_m"), 4) + "</td><td class=\"n\">" +
         num(r.number("tree_nodes_peak")) + "</td><td class=\"n\">" +
         num(r.number("planner_bytes_peak")) + "</td></tr>\n";
  }
  h += "</table>\n</section>\n";
  const std::string path = out_dir + "/report.html";
  writeText(path, page("hapsim comparison", h));
  return path;
}

}  // namespace hapsim::render
