#include "scenarios/validation/summary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <tuple>

#include "core/stats.h"
#include "core/units.h"
#include "engine/rigs.h"
#include "scenarios/validation/stats.h"

namespace hapsim::scenarios {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// the rates' two-sided intervals
constexpr double kIntervalConfidence = 0.95;

// a grid cell on the sensed map, for the recommendation
struct Cell {
  double alpha, beta;
  long accepted, failures;
  double upper;  // one-sided Clopper-Pearson bound on the false-accept rate at spec.confidence
};

// one cell's counts on one map with their rates; `traversable` and `failed` are the vehicle's
// edge totals
nlohmann::json mapJson(const CellCounts& c, double upper, long traversable, long failed) {
  return {
      {"accepted", c.accepted},
      {"failures", c.failures},
      {"failures_by_outcome", c.failures_by_outcome},
      {"rejected_traversable", c.rejected_traversable},
      {"false_accept", rateJson(c.failures, c.accepted, kIntervalConfidence)},
      {"false_accept_upper", upper},
      {"false_reject", rateJson(c.rejected_traversable, traversable, kIntervalConfidence)},
      {"failed_accepted_fraction", ratio(c.failures, failed)},
      {"traversable_accepted_fraction", ratio(traversable - c.rejected_traversable, traversable)}};
}

// the recommendation from the sensed map's cells (α-major): among the cells with no observed
// failure, a one-sided bound within max_false_accept and α below the rigs' limit, the one that
// accepts the most edges (the least conservative safe pair: acceptance grows with α and β, so
// "largest" is taken in that order), ties to the larger α, then the larger β; with the frontier
// it was picked from and the first failing α beside it
nlohmann::json recommend(const ValidateSpec& spec, const std::vector<Cell>& sensed,
                         double limit_deg) {
  const size_t nb = spec.slope_sum_max.size();
  const Cell* best = nullptr;
  bool capped = false;
  for (const Cell& c : sensed) {
    if (c.failures != 0 || c.upper > spec.max_false_accept) continue;
    if (std::atan(c.alpha) * kRadToDeg >= limit_deg) {
      capped = true;
      continue;
    }
    if (!best ||
        std::tie(c.accepted, c.alpha, c.beta) > std::tie(best->accepted, best->alpha, best->beta))
      best = &c;
  }
  // per β the largest safe α: the frontier the recommendation was picked from
  nlohmann::json frontier = nlohmann::json::array();
  for (size_t j = 0; j < nb; ++j) {
    const Cell* top = nullptr;
    for (size_t i = 0; i < spec.slope_max.size(); ++i) {
      // failures only grow with α; a bound too loose at small α may tighten further on
      const Cell& c = sensed[i * nb + j];
      if (c.failures != 0 || std::atan(c.alpha) * kRadToDeg >= limit_deg) break;
      if (c.upper <= spec.max_false_accept) top = &c;
    }
    frontier.push_back(
        {{"slope_sum_max", spec.slope_sum_max[j]},
         {"slope_max_deg",
          top ? nlohmann::json(std::atan(top->alpha) * kRadToDeg) : nlohmann::json(nullptr)},
         {"accepted_edges", top ? nlohmann::json(top->accepted) : nlohmann::json(nullptr)}});
  }
  nlohmann::json rec = {{"found", best != nullptr},
                        {"confidence", spec.confidence},
                        {"max_false_accept", spec.max_false_accept},
                        {"limit_deg", limit_deg},
                        {"capped_by_rigs", capped},
                        {"frontier", frontier}};
  if (best) {
    rec["slope_max"] = best->alpha;
    rec["slope_max_deg"] = std::atan(best->alpha) * kRadToDeg;
    rec["slope_sum_max"] = best->beta;
    rec["accepted_edges"] = best->accepted;
    rec["failures"] = best->failures;
    rec["false_accept_upper"] = best->upper;
    rec["below_limits"] = std::atan(best->alpha) * kRadToDeg < limit_deg;
    // the smallest α of the grid at this β where a failure was accepted: the margin's other side
    nlohmann::json first_fail = nullptr;
    for (const Cell& c : sensed)
      if (c.beta == best->beta && c.failures > 0) {
        first_fail = {{"slope_max", c.alpha},
                      {"slope_max_deg", std::atan(c.alpha) * kRadToDeg},
                      {"accepted", c.accepted},
                      {"failures", c.failures}};
        break;
      }
    rec["first_failing"] = first_fail;
  } else {
    for (const char* k : {"slope_max", "slope_max_deg", "slope_sum_max", "accepted_edges",
                          "failures", "false_accept_upper", "below_limits", "first_failing"})
      rec[k] = nullptr;
  }
  return rec;
}

}  // namespace

nlohmann::json rigsJson(const ValidateSpec& spec, int vehicle) {
  const engine::VehicleDef& v = spec.vehicles.at(static_cast<size_t>(vehicle));
  if (!spec.rigs) return {{"vehicle", v.name}, {"skipped", true}};
  double ground_mu = kInf;
  for (const ValidateTerrain& t : spec.terrains)
    ground_mu = std::min(ground_mu, t.terrain.friction);
  const engine::VehicleStatics st = engine::computeStatics(v);
  const engine::TiltResult lat = engine::tiltLateral(v);
  const engine::TiltResult pitch = engine::tiltPitch(v);
  engine::InclineDef incline;
  incline.ground_friction = ground_mu;
  const double climb = engine::maxClimbDeg(v, v.wheel_friction, incline);
  const double mu = v.wheel_friction * ground_mu;
  const double traction = std::atan(mu) * kRadToDeg;
  const double tip = lat.tipped ? lat.tip_deg : st.tip_deg;
  const double pitch_over = pitch.tipped ? pitch.tip_deg : st.pitch_over_deg;
  const double limit = std::min({tip, pitch_over, climb, traction, st.torque_climb_deg});
  return {{"vehicle", v.name},
          {"tip_deg", lat.tip_deg},
          {"tip_lift_deg", lat.lift_deg},
          {"tip_analytic_deg", st.tip_deg},
          {"pitch_over_deg", pitch.tip_deg},
          {"pitch_over_analytic_deg", st.pitch_over_deg},
          {"climb_deg", climb},
          {"mu", mu},
          {"traction_deg", traction},
          {"torque_climb_deg", st.torque_climb_deg},
          {"limit_deg", limit}};
}

nlohmann::json summarize(const ValidateSpec& spec, const std::vector<EdgeTrial>& trials,
                         int vehicle, const nlohmann::json& rigs) {
  std::vector<const EdgeTrial*> mine;
  for (const EdgeTrial& t : trials)
    if (t.vehicle == vehicle) mine.push_back(&t);
  long failed_total = 0, traversable_total = 0;
  std::map<std::string, long> outcomes;  // by name: the JSON object's order
  for (const EdgeTrial* t : mine) {
    const Outcome o = t->outcome();
    ++outcomes[toString(o)];
    (o == Outcome::traversed ? traversable_total : failed_total) += 1;
  }
  const size_t nb = spec.slope_sum_max.size();
  nlohmann::json cells = nlohmann::json::array();
  std::vector<Cell> sensed;
  for (size_t i = 0; i < spec.slope_max.size(); ++i)
    for (size_t j = 0; j < nb; ++j) {
      const size_t bit = i * nb + j;
      nlohmann::json cell = {{"slope_max", spec.slope_max[i]},
                             {"slope_max_deg", std::atan(spec.slope_max[i]) * kRadToDeg},
                             {"slope_sum_max", spec.slope_sum_max[j]}};
      for (const bool on_sensed : {true, false}) {
        const CellCounts c = countCell(mine, bit, on_sensed);
        const double upper = clopperPearsonUpper(c.failures, c.accepted, spec.confidence);
        cell[on_sensed ? "sensed" : "true"] = mapJson(c, upper, traversable_total, failed_total);
        if (on_sensed)
          sensed.push_back(
              {spec.slope_max[i], spec.slope_sum_max[j], c.accepted, c.failures, upper});
      }
      cells.push_back(cell);
    }
  nlohmann::json alpha_deg = nlohmann::json::array();
  for (double a : spec.slope_max) alpha_deg.push_back(std::atan(a) * kRadToDeg);
  return {{"vehicle", spec.vehicles.at(static_cast<size_t>(vehicle)).name},
          {"edges", mine.size()},
          {"outcomes", outcomes},
          {"grid",
           {{"slope_max", spec.slope_max},
            {"slope_max_deg", alpha_deg},
            {"slope_sum_max", spec.slope_sum_max},
            {"order", "slope_max-major: cells[i * len(slope_sum_max) + j]"},
            {"cells", cells}}},
          {"recommended", recommend(spec, sensed, rigs.value("limit_deg", 90.0))},
          {"rigs", rigs}};
}

}  // namespace hapsim::scenarios
