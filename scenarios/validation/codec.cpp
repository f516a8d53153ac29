#include "scenarios/validation/codec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/input_error.h"
#include "core/outcome.h"
#include "core/units.h"

namespace hapsim::scenarios {

namespace {

// a drive's outcome read back from a chunk; anything else is an InputError naming `where`
Outcome driveOutcome(const std::string& name, const std::string& where) {
  Outcome o{};
  if (parse(name, o) && isDriveOutcome(o)) return o;
  std::string names = toString(Outcome::traversed);
  for (Outcome f : kDriveFailures) names += std::string(", ") + toString(f);
  throw InputError(where + ": outcome '" + name + "' is not one of " + names);
}

}  // namespace

nlohmann::json toJson(const EdgePlan& plan, const ValidateSpec& spec) {
  nlohmann::json edges = nlohmann::json::array();
  for (const PlannedEdge& e : plan.edges)
    edges.push_back({{"id", e.id},
                     {"terrain", e.terrain},
                     {"ax", e.a.x()},
                     {"ay", e.a.y()},
                     {"bx", e.b.x()},
                     {"by", e.b.y()},
                     {"heading", e.heading},
                     {"true_max_slope", e.true_max_slope},
                     {"true_slope_sum", e.true_slope_sum},
                     {"roughness", e.roughness},
                     {"slope_bin", e.slope_bin},
                     {"roughness_bin", e.roughness_bin}});
  return {{"script_hash", spec.hash()},
          {"candidates_drawn", plan.candidates_drawn},
          {"stratum_candidates", plan.stratum_candidates},
          {"edges", edges}};
}

EdgePlan edgePlanFromJson(const nlohmann::json& j) {
  EdgePlan p;
  p.candidates_drawn = j.at("candidates_drawn").get<long long>();
  p.stratum_candidates = j.at("stratum_candidates").get<std::vector<int>>();
  for (const auto& e : j.at("edges")) {
    PlannedEdge x;
    x.id = e.at("id").get<int>();
    x.terrain = e.at("terrain").get<int>();
    x.a = {e.at("ax").get<double>(), e.at("ay").get<double>()};
    x.b = {e.at("bx").get<double>(), e.at("by").get<double>()};
    x.heading = e.at("heading").get<double>();
    x.true_max_slope = e.at("true_max_slope").get<double>();
    x.true_slope_sum = e.at("true_slope_sum").get<double>();
    x.roughness = e.at("roughness").get<double>();
    x.slope_bin = e.at("slope_bin").get<int>();
    x.roughness_bin = e.at("roughness_bin").get<int>();
    p.edges.push_back(x);
  }
  return p;
}

nlohmann::json toJson(const EdgeTrial& t) {
  nlohmann::json drives = nlohmann::json::array();
  for (const DriveResult& d : t.drives)
    drives.push_back({{"outcome", toString(d.outcome)},
                      {"reason", d.reason},
                      {"max_roll_deg", d.max_roll_deg},
                      {"max_pitch_deg", d.max_pitch_deg},
                      {"max_abs_ltr", d.max_abs_ltr},
                      {"max_slip", d.max_slip},
                      {"time_s", d.time_s}});
  return {{"edge", t.edge},
          {"vehicle", t.vehicle},
          {"sensed_max_slope", t.sensed_max_slope},
          {"sensed_slope_sum", t.sensed_slope_sum},
          {"sensed_result", t.sensed_result},
          {"accept_sensed", t.accept_sensed},
          {"accept_true", t.accept_true},
          {"drives", drives}};
}

EdgeTrial edgeTrialFromJson(const nlohmann::json& j) {
  EdgeTrial t;
  t.edge = j.at("edge").get<int>();
  t.vehicle = j.at("vehicle").get<int>();
  t.sensed_max_slope = j.at("sensed_max_slope").get<double>();
  t.sensed_slope_sum = j.at("sensed_slope_sum").get<double>();
  t.sensed_result = j.at("sensed_result").get<std::string>();
  t.accept_sensed = j.at("accept_sensed").get<std::string>();
  t.accept_true = j.at("accept_true").get<std::string>();
  for (const auto& d : j.at("drives")) {
    DriveResult r;
    r.outcome =
        driveOutcome(d.at("outcome").get<std::string>(),
                     "edge " + std::to_string(t.edge) + ", vehicle " + std::to_string(t.vehicle) +
                         ", drive " + std::to_string(t.drives.size() + 1));
    r.reason = d.at("reason").get<std::string>();
    r.max_roll_deg = d.at("max_roll_deg").get<double>();
    r.max_pitch_deg = d.at("max_pitch_deg").get<double>();
    r.max_abs_ltr = d.at("max_abs_ltr").get<double>();
    r.max_slip = d.at("max_slip").get<double>();
    r.time_s = d.at("time_s").get<double>();
    t.drives.push_back(r);
  }
  return t;
}

std::string edgesCsv(const ValidateSpec& spec, const EdgePlan& plan,
                     const std::vector<EdgeTrial>& trials) {
  std::string out =
      "edge,terrain,vehicle,speed,ax,ay,bx,by,heading_deg,slope_bin,roughness_bin,"
      "true_max_slope_deg,true_slope_sum,roughness_m,sensed_result,sensed_max_slope_deg,"
      "sensed_slope_sum,outcome,edge_outcome,max_roll_deg,max_pitch_deg,max_abs_ltr,max_slip_m,"
      "time_s,accept_sensed,accept_true,reason\n";
  char row[512];
  for (const EdgeTrial& t : trials) {
    const PlannedEdge& e = plan.edges.at(static_cast<size_t>(t.edge));
    for (size_t s = 0; s < t.drives.size(); ++s) {
      const DriveResult& d = t.drives[s];
      std::string reason = d.reason;
      std::replace(reason.begin(), reason.end(), ',', ';');
      std::replace(reason.begin(), reason.end(), '"', '\'');
      std::snprintf(
          row, sizeof row,
          "%d,%s,%s,%.3f,%.4f,%.4f,%.4f,%.4f,%.2f,%d,%d,%.3f,%.4f,%.5f,%s,%.3f,%.4f,%s,%s,%.2f,"
          "%.2f,%.3f,%.4f,%.3f,",
          e.id, spec.terrains.at(static_cast<size_t>(e.terrain)).name.c_str(),
          spec.vehicles.at(static_cast<size_t>(t.vehicle)).name.c_str(), spec.speeds.at(s), e.a.x(),
          e.a.y(), e.b.x(), e.b.y(), e.heading * kRadToDeg, e.slope_bin, e.roughness_bin,
          std::atan(e.true_max_slope) * kRadToDeg, e.true_slope_sum, e.roughness,
          t.sensed_result.c_str(), std::atan(t.sensed_max_slope) * kRadToDeg, t.sensed_slope_sum,
          toString(d.outcome), toString(t.outcome()), d.max_roll_deg, d.max_pitch_deg,
          d.max_abs_ltr, d.max_slip, d.time_s);
      out += row;
      out += t.accept_sensed;
      out += ',';
      out += t.accept_true;
      out += ',';
      out += reason;
      out += '\n';
    }
  }
  return out;
}

}  // namespace hapsim::scenarios
