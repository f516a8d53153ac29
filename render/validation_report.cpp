#include "render/validation_report.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "render/plot.h"
#include "render/report.h"

namespace hapsim::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// at most this many β curves on the ROC plot (spread over the grid's β values)
constexpr size_t kMaxRocCurves = 6;
constexpr const char* kCurveColors[] = {"#1f77b4", "#d62728", "#2ca02c",
                                        "#9467bd", "#ff7f0e", "#17becf"};

std::string cellText(const json& v, int digits = 4) {
  if (v.is_number()) return num(v.get<double>(), digits);
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_null()) return "–";
  if (v.is_string()) return htmlEscape(v.get<std::string>());
  return htmlEscape(v.dump());
}

// "0.5, 1" for a JSON array of numbers (other values as cellText)
std::string listText(const json& v) {
  if (!v.is_array()) return cellText(v);
  std::string s;
  for (const json& e : v) s += (s.empty() ? "" : ", ") + cellText(e);
  return s;
}

// "fell_off 4, tipped 1" for a JSON object of counts
std::string countsText(const json& v) {
  if (!v.is_object()) return cellText(v);
  std::string s;
  for (const auto& [k, n] : v.items())
    s += (s.empty() ? "" : ", ") + htmlEscape(k) + " " + cellText(n);
  return s;
}

const json& cellAt(const json& grid, size_t i, size_t j) {
  return grid["cells"][i * grid["slope_sum_max"].size() + j];
}

// x tics at the grid's α (deg), y tics at its β, for plots over cell indices
std::string gridTics(const json& grid) {
  std::string s = "set xtics (";
  for (size_t i = 0; i < grid["slope_max_deg"].size(); ++i)
    s += std::string(i ? ", " : "") + gnuplotQuote(num(grid["slope_max_deg"][i].get<double>(), 3)) +
         " " + std::to_string(i);
  s += ")\nset ytics (";
  for (size_t j = 0; j < grid["slope_sum_max"].size(); ++j)
    s += std::string(j ? ", " : "") + gnuplotQuote(num(grid["slope_sum_max"][j].get<double>(), 3)) +
         " " + std::to_string(j);
  return s + ")\n";
}

Plot heatMap(const std::string& dir, const std::string& rel, const json& v) {
  const json& grid = v["grid"];
  const size_t na = grid["slope_max"].size(), nb = grid["slope_sum_max"].size();
  std::vector<double> xi, yi, rate, k, n;
  for (size_t i = 0; i < na; ++i)
    for (size_t j = 0; j < nb; ++j) {
      const json& m = cellAt(grid, i, j)["sensed"];
      xi.push_back(static_cast<double>(i));
      yi.push_back(static_cast<double>(j));
      const double acc = m["accepted"].get<double>();
      k.push_back(m["failures"].get<double>());
      n.push_back(acc);
      rate.push_back(acc > 0 ? m["failures"].get<double>() / acc : 0.0);
    }
  std::string body = dataBlock("fa", {xi, yi, rate, k, n});
  body += gridTics(grid);
  body += "set xrange [-0.5:" + num(na - 0.5) + "]\nset yrange [-0.5:" + num(nb - 0.5) + "]\n";
  body +=
      "set xlabel 'α = slope_max (deg)'\nset ylabel 'β = slope_sum_max'\nunset grid\n"
      "set cblabel 'false-accept rate'\nset cbrange [0:*]\n"
      "set palette defined (0 '#f7fbff', 0.001 '#fee0d2', 1 '#a50f15')\nset key off\n";
  const json& rec = v["recommended"];
  if (rec.value("found", false)) {
    for (size_t i = 0; i < na; ++i)
      for (size_t j = 0; j < nb; ++j)
        if (grid["slope_max"][i] == rec["slope_max"] &&
            grid["slope_sum_max"][j] == rec["slope_sum_max"])
          body += "set object 1 rectangle from " + num(i - 0.5) + "," + num(j - 0.5) + " to " +
                  num(i + 0.5) + "," + num(j + 0.5) +
                  " front fillstyle empty border lc rgb '#1a7f37' lw 3\n";
  }
  body +=
      // one solid box per cell: `with image` came out smoothed across cells in a browser,
      // showing rates between grid values that were never measured
      "plot $fa using 1:2:(0.5):(0.5):3 with boxxyerror fs solid 1.0 noborder fc palette, $fa "
      "using 1:2:(sprintf('%d/%d', $4, $5)) with labels "
      "font ',10' tc rgb '#222222'\n";
  return runGnuplot(dir, rel, body);
}

// the β column a per-α plot shows: the recommendation's, else the largest
size_t focusBeta(const json& v) {
  const json& grid = v["grid"];
  const json& rec = v["recommended"];
  const size_t nb = grid["slope_sum_max"].size();
  if (rec.value("found", false))
    for (size_t j = 0; j < nb; ++j)
      if (grid["slope_sum_max"][j] == rec["slope_sum_max"]) return j;
  return nb - 1;
}

Plot ratePlot(const std::string& dir, const std::string& rel, const json& v) {
  const json& grid = v["grid"];
  const size_t na = grid["slope_max"].size(), jb = focusBeta(v);
  std::string data, plot;
  int s = 0;
  for (const char* which : {"sensed", "true"}) {
    std::vector<double> a, r, lo, hi;
    for (size_t i = 0; i < na; ++i) {
      const json& m = cellAt(grid, i, jb)[which]["false_accept"];
      if (!m["rate"].is_number()) continue;
      a.push_back(grid["slope_max_deg"][i].get<double>() + (s ? 0.3 : -0.3));
      r.push_back(m["rate"].get<double>());
      lo.push_back(m["ci"][0].get<double>());
      hi.push_back(m["ci"][1].get<double>());
    }
    if (a.empty()) continue;
    const std::string name = std::string("r") + which;
    data += dataBlock(name, {a, r, lo, hi});
    const std::string color = kCurveColors[s];
    plot += std::string(plot.empty() ? "plot " : ", ") + "$" + name +
            " using 1:2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '" + color + "' title " +
            gnuplotQuote(std::string(s ? "true terrain (control)" : "sensed map") +
                         ", 95% Clopper-Pearson") +
            ", $" + name + " using 1:2 with lines lc rgb '" + color + "' notitle";
    ++s;
  }
  if (plot.empty()) return {"", "No accepted edges in this column, so no false-accept curve."};
  const std::string body = data + "set xlabel 'α = slope_max (deg), β = " +
                           num(grid["slope_sum_max"][jb].get<double>(), 4) +
                           "'\nset ylabel 'false-accept rate'\nset yrange [0:*]\n" + plot + "\n";
  return runGnuplot(dir, rel, body);
}

Plot rocPlot(const std::string& dir, const std::string& rel, const json& v) {
  const json& grid = v["grid"];
  const size_t na = grid["slope_max"].size(), nb = grid["slope_sum_max"].size();
  std::vector<size_t> betas;
  for (size_t c = 0; c < std::min(nb, kMaxRocCurves); ++c)
    betas.push_back(nb <= kMaxRocCurves ? c : c * (nb - 1) / (kMaxRocCurves - 1));
  std::string data, plot;
  int s = 0;
  for (size_t jb : betas) {
    std::vector<double> x, y;
    for (size_t i = 0; i < na; ++i) {
      const json& m = cellAt(grid, i, jb)["sensed"];
      if (!m["failed_accepted_fraction"].is_number() ||
          !m["traversable_accepted_fraction"].is_number())
        continue;
      x.push_back(m["failed_accepted_fraction"].get<double>());
      y.push_back(m["traversable_accepted_fraction"].get<double>());
    }
    if (x.empty()) continue;
    const std::string name = "roc" + std::to_string(s);
    data += dataBlock(name, {x, y});
    plot += std::string(plot.empty() ? "plot " : ", ") + "$" + name +
            " using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '" +
            kCurveColors[s % std::size(kCurveColors)] + "' title " +
            gnuplotQuote("β = " + num(grid["slope_sum_max"][jb].get<double>(), 4));
    ++s;
  }
  if (plot.empty())
    return {"", "Every edge traversed or every edge failed, so there is no ROC-style curve."};
  const std::string body = data +
                           "set xlabel 'failing edges accepted (share), α rising along each "
                           "curve'\nset ylabel 'traversable edges accepted (share)'\n"
                           "set xrange [0:1]\nset yrange [0:1]\n" +
                           plot + "\n";
  return runGnuplot(dir, rel, body);
}

std::string gridTable(const json& v) {
  const json& grid = v["grid"];
  const size_t na = grid["slope_max"].size(), nb = grid["slope_sum_max"].size();
  std::string h =
      "<p>Each cell: false accepts / accepted edges on the sensed map (true terrain in "
      "brackets); below, the false-reject rate (rejected / traversable).</p>\n<table>\n<tr><th>α "
      "(deg) \\ β</th>";
  for (size_t j = 0; j < nb; ++j)
    h += "<th>" + num(grid["slope_sum_max"][j].get<double>(), 4) + "</th>";
  h += "</tr>\n";
  for (size_t i = 0; i < na; ++i) {
    h += "<tr><th>" + num(grid["slope_max_deg"][i].get<double>(), 4) + "</th>";
    for (size_t j = 0; j < nb; ++j) {
      const json& c = cellAt(grid, i, j);
      const json &s = c["sensed"], &t = c["true"];
      h += "<td class=\"n\">" + cellText(s["failures"]) + "/" + cellText(s["accepted"]) + " [" +
           cellText(t["failures"]) + "/" + cellText(t["accepted"]) + "]<br>FR " +
           cellText(s["false_reject"]["rate"], 3) + "</td>";
    }
    h += "</tr>\n";
  }
  return h + "</table>\n";
}

std::string keyValueTable(const json& obj,
                          const std::vector<std::pair<const char*, const char*>>& rows) {
  std::string h = "<table>\n";
  for (const auto& [key, label] : rows)
    if (obj.contains(key))
      h += std::string("<tr><th>") + label + "</th><td class=\"n\">" + cellText(obj[key]) +
           "</td></tr>\n";
  return h + "</table>\n";
}

}  // namespace

std::string writeValidationReport(const std::string& dir) {
  const fs::path file = fs::path(dir) / "validation.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (!j.contains("vehicles") || !j["vehicles"].is_array())
    throw std::runtime_error(file.string() + ": no vehicles array (not a validation folder?)");
  const std::string name = j.value("name", std::string("validation"));
  std::string body = "<h1>α/β validation: " + htmlEscape(name) + "</h1>\n";
  body += "<p>" + cellText(j["edges"]) + " edges of " + cellText(j["edge_length_m"]) + " m on " +
          std::to_string(j["terrains"].size()) + " terrains, driven from rest at " +
          listText(j["speeds"]) + " m/s; seed " + cellText(j["seed"]) +
          ". Method: docs/validate.md; every edge in <a href=\"edges.csv\">edges.csv</a>.</p>\n";
  body += "<table>\n<tr><th>terrain</th><th>source</th><th>z scale</th><th>edges</th></tr>\n";
  for (const json& t : j["terrains"])
    body += "<tr><td>" + cellText(t["name"]) + "</td><td>" + cellText(t["source"]) +
            "</td><td class=\"n\">" + cellText(t["z_scale"]) + "</td><td class=\"n\">" +
            cellText(t["edges"]) + "</td></tr>\n";
  body += "</table>\n";

  int k = 0;
  for (const json& v : j["vehicles"]) {
    const std::string vname = v.value("vehicle", std::string("vehicle"));
    const std::string tag = std::to_string(k++);
    body += "<h2>Vehicle " + htmlEscape(vname) + "</h2>\n";
    const json& rec = v["recommended"];
    if (rec.value("found", false)) {
      body += "<p class=\"outcome reached\">recommended α = " +
              num(rec["slope_max_deg"].get<double>(), 4) + "° (slope_max " +
              num(rec["slope_max"].get<double>(), 4) +
              "), β = " + num(rec["slope_sum_max"].get<double>(), 4) + "</p>\n";
    } else {
      body +=
          "<p class=\"outcome other\">no recommendation: no grid cell has zero failures "
          "with enough accepted edges</p>\n";
    }
    body += keyValueTable(rec,
                          {{"accepted_edges", "accepted edges behind it"},
                           {"failures", "failures among them"},
                           {"false_accept_upper", "one-sided upper bound on the false-accept rate"},
                           {"confidence", "confidence of the bound"},
                           {"max_false_accept", "bound required"},
                           {"limit_deg", "rig limit (deg)"},
                           {"below_limits", "α below the rig limit"},
                           {"capped_by_rigs", "larger α excluded by the rig limit"}});
    body += "<h3>Rigs (hapsim tilt)</h3>\n";
    body += keyValueTable(v["rigs"], {{"tip_deg", "lateral tip, measured (deg)"},
                                      {"tip_analytic_deg", "lateral tip, atan(lever / H) (deg)"},
                                      {"pitch_over_deg", "pitch-over, measured (deg)"},
                                      {"pitch_over_analytic_deg", "pitch-over, analytic (deg)"},
                                      {"climb_deg", "steepest climb, incline rig (deg)"},
                                      {"mu", "contact μ (tyre x ground)"},
                                      {"traction_deg", "traction limit atan(μ) (deg)"},
                                      {"torque_climb_deg", "torque limit (deg)"},
                                      {"limit_deg", "the lowest of these (deg)"}});
    body += "<h3>False accepts over the grid (sensed map)</h3>\n" +
            plotHtml(heatMap(dir, "plots/heatmap_" + tag + ".svg", v), "false-accept heat map");
    body += "<h3>False-accept rate against α</h3>\n" +
            plotHtml(ratePlot(dir, "plots/false_accept_" + tag + ".svg", v), "false-accept rate");
    body += "<h3>ROC-style curves (sensed map)</h3>\n" +
            plotHtml(rocPlot(dir, "plots/roc_" + tag + ".svg", v), "ROC-style curves");
    body += "<h3>The grid</h3>\n" + gridTable(v);
    body += "<p>Edge outcomes: " + countsText(v["outcomes"]) + "</p>\n";
  }

  if (j.contains("closed_loop") && j["closed_loop"].is_object()) {
    const json& cl = j["closed_loop"];
    body += "<h2>Closed loop at the recommendation</h2>\n<p>slope_max_deg = " +
            cellText(cl["slope_max_deg"]) + ", slope_sum_max = " + cellText(cl["slope_sum_max"]) +
            "; tip-overs: <b>" + cellText(cl["tipped"]) + "</b></p>\n";
    body +=
        "<table>\n<tr><th>scenario</th><th>outcome</th><th>max roll</th><th>max pitch</th><th>max "
        "|LTR|</th><th>sim time (s)</th></tr>\n";
    for (const json& r : cl["runs"])
      body += "<tr><td>" + cellText(r["scenario"]) + "</td><td>" + cellText(r["outcome"]) +
              "</td><td class=\"n\">" + cellText(r["max_roll_deg"]) + "</td><td class=\"n\">" +
              cellText(r["max_pitch_deg"]) + "</td><td class=\"n\">" + cellText(r["max_abs_ltr"]) +
              "</td><td class=\"n\">" + cellText(r["sim_time_s"]) + "</td></tr>\n";
    body += "</table>\n";
  }
  const std::string out = (fs::path(dir) / "validation.html").string();
  writeText(out, page("validation " + name, body));
  return out;
}

}  // namespace hapsim::render
