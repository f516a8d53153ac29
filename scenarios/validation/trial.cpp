#include "scenarios/validation/trial.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <limits>
#include <optional>

#include "core/hash.h"
#include "core/rng.h"
#include "core/units.h"
#include "engine/terrain_edit.h"
#include "engine/vehicle_sim.h"
#include "planner/feasibility.h"
#include "planner/follower.h"
#include "planner/operating_area.h"
#include "scenarios/drive_session.h"
#include "scenarios/sensing.h"

namespace hapsim::scenarios {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// the drive's terrain is the edge's and its sensing poses' box grown by this much (m): the
// vehicle's half diagonal (0.6 m) plus room to slide before the slip bound ends the drive
constexpr double kPatchMargin = 2.0;
// arrived: the base is within the follower's stop distance of the edge end plus this (m)
constexpr double kArriveSlack = 0.05;
// the drive times out (stuck) after time_factor x the nominal time plus this (s)
constexpr double kStallGraceS = 1.0;

// an EdgeResult as sensed_result names it
const char* resultName(planner::EdgeResult r) {
  switch (r) {
    case planner::EdgeResult::ok:
      return "ok";
    case planner::EdgeResult::too_steep:
      return "too_steep";
    case planner::EdgeResult::too_bumpy:
      return "too_bumpy";
    case planner::EdgeResult::body_contact:
      return "body_contact";
    case planner::EdgeResult::unknown:
      return "unknown";
    case planner::EdgeResult::outside:
      return "outside";
  }
  return "?";
}

// one trial's seed (the LiDAR's noise): the same edge scans the same in any process and order
uint64_t trialSeed(uint64_t seed, int edge, int vehicle) {
  Fnv1a h;
  h.value(seed);
  h.value(edge);
  h.value(vehicle);
  return h.digest();
}

// nominal time (s) to drive `length` from rest at the follower's slowest slope speed
double nominalTime(double length, double speed, const planner::FollowerParams& f) {
  const double v = speed * f.slope_speed_min_ratio;
  const double ramp = v * v / (2 * f.max_accel);
  return length >= ramp ? length / v + v / (2 * f.max_accel) : std::sqrt(2 * length / f.max_accel);
}

// one drive from rest along `e` at `speed` on `patch`, the follower slowing on the slopes of
// `view`; the session settles and follows at the runner's rates
DriveResult drive(const ValidateSpec& spec, const engine::Terrain& patch,
                  const engine::VehicleDef& vehicle, const PlannedEdge& e, double speed,
                  const MapView& view) {
  DriveResult r;
  const double length = (e.b - e.a).norm();
  const Eigen::Vector2d d = (e.b - e.a) / length, n(-d.y(), d.x());
  const double slip_max = spec.slipMax(vehicle);
  const Eigen::Isometry3d base = engine::restingPose(patch, vehicle, {e.a.x(), e.a.y(), e.heading});
  planner::FollowerParams fp = spec.planner.follower;
  fp.max_speed = std::min(speed, 10.0);
  DriveSession session(patch, vehicle, base, fp, engine::WorldDef{}, spec.monitor);
  const engine::VehicleSim& sim = session.sim();
  const std::vector<Eigen::Vector3d> path = {{e.a.x(), e.a.y(), 0.0}, {e.b.x(), e.b.y(), 0.0}};
  const double limit = spec.time_factor * nominalTime(length, speed, fp) + kStallGraceS;

  // the outcome of the step just taken, or none while the drive goes on
  auto judge = [&]() -> std::optional<Outcome> {
    const engine::VehicleSample& s = sim.monitor().last();
    const Eigen::Vector2d q = s.position.head<2>() - e.a;
    const double cross = std::fabs(q.dot(n)), back = -q.dot(d);
    r.max_slip = std::max(r.max_slip, std::max(cross, back));
    if (const std::optional<Outcome> o = sim.monitor().outcome()) {
      // the monitor's outcomes: tipped, stuck, fell_off, physics_error
      r.reason = *o == Outcome::fell_off ? "fell off the terrain patch: " + sim.monitor().reason()
                                         : sim.monitor().reason();
      return o;
    }
    char why[128];
    if (cross > slip_max) {
      std::snprintf(why, sizeof why, "%.3f m off the edge's line > slip_max %.3f m", cross,
                    slip_max);
      r.reason = why;
      return Outcome::fell_off;
    }
    if (back > slip_max) {
      std::snprintf(why, sizeof why, "%.3f m back behind the edge start > slip_max %.3f m", back,
                    slip_max);
      r.reason = why;
      return Outcome::fell_off;
    }
    return std::nullopt;
  };

  std::optional<Outcome> outcome;
  session.settle(spec.settle_s, [&] { return (outcome = judge()).has_value(); });
  const double t0 = session.startTime();
  double arrived_at = -1;
  while (!outcome) {
    // after arriving the follower is given no path: it stops the robot under its own limits
    if (session.followerDue()) {
      if (arrived_at < 0)
        session.follow(path, &view);
      else
        session.follow({}, &view);
    }
    session.step();
    outcome = judge();
    if (outcome) break;
    const double now = sim.time();
    const Eigen::Vector2d xy = sim.monitor().last().position.head<2>();
    if (arrived_at < 0 && (xy - e.b).norm() <= fp.stop_distance + kArriveSlack) arrived_at = now;
    if (arrived_at >= 0 && now - arrived_at >= spec.hold_s - 1e-9) {
      outcome = Outcome::traversed;
      r.reason = "reached the edge end and stood";
    } else if (arrived_at < 0 && now - t0 > limit) {
      char why[128];
      std::snprintf(why, sizeof why, "%.2f m short of the edge end after %.1f s", (xy - e.b).norm(),
                    now - t0);
      outcome = Outcome::stuck;
      r.reason = why;
    }
  }
  r.outcome = *outcome;
  const engine::Monitor& m = sim.monitor();
  r.max_roll_deg = m.maxAbsRoll() * kRadToDeg;
  r.max_pitch_deg = m.maxAbsPitch() * kRadToDeg;
  r.max_abs_ltr = m.maxAbsLtr();
  r.time_s = sim.time() - t0;
  return r;
}

}  // namespace

bool isDriveOutcome(Outcome o) {
  return o == Outcome::traversed || std::find(std::begin(kDriveFailures), std::end(kDriveFailures),
                                              o) != std::end(kDriveFailures);
}

Outcome EdgeTrial::outcome() const {
  for (Outcome worst : kDriveFailures)
    for (const DriveResult& d : drives)
      if (d.outcome == worst) return worst;
  return Outcome::traversed;
}

bool acceptAsPathEnd(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                     const planner::HapParams& p) {
  return planner::checkEdge(map, a, b, p).ok() &&
         planner::clearAheadOfEnd(map, b, (b - a).normalized(), p);
}

EdgeTrial runEdgeTrial(const ValidateSpec& spec, const ValidationTerrain& terrain,
                       const PlannedEdge& e, int vehicle) {
  const engine::VehicleDef& veh = spec.vehicles.at(static_cast<size_t>(vehicle));
  EdgeTrial t;
  t.edge = e.id;
  t.vehicle = vehicle;
  const Eigen::Vector2d d = (e.b - e.a).normalized();
  const double behind = spec.sense_from;
  // the patch the sensing poses and the drive stand on (groundHeight on it is cheap)
  Eigen::AlignedBox2d box;
  box.extend(e.a);
  box.extend(e.b);
  box.extend(Eigen::Vector2d(e.a - behind * d));
  box.min() -= Eigen::Vector2d::Constant(kPatchMargin);
  box.max() += Eigen::Vector2d::Constant(kPatchMargin);
  const engine::Terrain patch = engine::cropTerrain(terrain.terrain, box);

  // the planner's view after the scans on the way to the edge start
  Rng rng(trialSeed(spec.seed, e.id, vehicle));
  const std::vector<double> poses = spec.senseDistances();
  const Fence fence = terrainFence(terrain.terrain);
  // the trial drives on the view its approach built, never updated on the way: by default the
  // blind zone is filled round every approach pose (blind_fill_start_only off), or the frozen
  // view would lack the ground about the edge's start that a driving robot sees come into view;
  // sense.blind_fill_start_only takes the closed loop's rule, which leaves shadows unknown
  engine::ElevationMapDef map_def = spec.map;
  map_def.blind_fill_start_only = spec.sense_blind_fill_start_only;
  Sensing sensing(spec.lidar, map_def, veh, fence.area, e.a - poses[0] * d);
  GridMap sensed(1, 1, 1.0, {0, 0});
  for (double s : poses) {
    const Eigen::Vector2d p = e.a - s * d;
    sensing.sense(*terrain.caster, engine::restingPose(patch, veh, {p.x(), p.y(), e.heading}), &rng,
                  sensed);
  }
  // judged and driven as the planner and the follower read it: fenced to the operating area
  const planner::OperatingArea area = operatingArea(fence);
  const planner::FencedMap view(sensed, &area);

  // the same check the planner makes, at every (α, β), on the view and on the true map
  const planner::EdgeCheck open =
      planner::checkEdge(view, e.a, e.b, withThresholds(spec.planner.params, kNoSlopeLimit, kInf));
  t.sensed_max_slope = open.max_slope;
  t.sensed_slope_sum = open.slope_sum;
  t.sensed_result = resultName(open.result);
  for (double alpha : spec.slope_max)
    for (double beta : spec.slope_sum_max) {
      const planner::HapParams p = withThresholds(spec.planner.params, alpha, beta);
      t.accept_sensed += acceptAsPathEnd(view, e.a, e.b, p) ? '1' : '0';
      t.accept_true += acceptAsPathEnd(*terrain.truth, e.a, e.b, p) ? '1' : '0';
    }

  for (double speed : spec.speeds) t.drives.push_back(drive(spec, patch, veh, e, speed, view));
  return t;
}

}  // namespace hapsim::scenarios
