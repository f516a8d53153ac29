#include "engine/monitor.h"

#include <cmath>
#include <sstream>

#include "core/units.h"

namespace hapsim::engine {

namespace {

// a contact point counts when it is closer than this (m); Bullet keeps points up to its
// breaking threshold (~2 cm) in a manifold
constexpr double kTouchDistance = 1e-3;
// rule 3: a chassis contact normal within this angle of chassis up is a belly contact
constexpr double kBellyConeDeg = 60;
// rule 3: a contact supports the chassis when its normal is within 45 deg of world up
constexpr double kSupportCos = 0.7071;

std::string fmt(const char* what, double value_deg, double limit_deg, double hold_s) {
  std::ostringstream s;
  s.precision(3);
  s << what << " " << value_deg << " deg > " << limit_deg << " for " << hold_s << " s";
  return s.str();
}

// true once `cond` has held for `hold` seconds; `since` keeps the start time (-1 = not holding)
bool heldFor(bool cond, double t, double hold, double& since) {
  if (!cond) {
    since = -1;
    return false;
  }
  if (since < 0) since = t;
  return t - since >= hold - 1e-9;
}

}  // namespace

const VehicleSample& Monitor::update(const World& world, const Vehicle& vehicle) {
  VehicleSample s;
  s.t = world.time();
  const Eigen::Isometry3d base = vehicle.basePose();
  const Eigen::Matrix3d R = base.linear();
  s.position = base.translation();
  s.yaw = std::atan2(R(1, 0), R(0, 0));
  s.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  s.roll = std::atan2(R(2, 1), R(2, 2));
  s.v = vehicle.forwardSpeed();
  s.omega = vehicle.angularVelocity().z();

  // wheel loads and chassis contacts from the contact manifolds of the last step
  const double inv_dt = 1.0 / world.dt();
  // Bullet has no const manifold accessors
  auto& dispatcher = *const_cast<btDiscreteDynamicsWorld&>(world.bullet()).getDispatcher();
  const Eigen::Vector3d chassis_up = R.col(2);
  const double belly_cos = std::cos(kBellyConeDeg / kRadToDeg);
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* mf = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = mf->getBody0();
    const btCollisionObject* b = mf->getBody1();
    const bool a_part = vehicle.isPart(a), b_part = vehicle.isPart(b);
    if (a_part == b_part) continue;  // vehicle-internal or not the vehicle at all
    const btCollisionObject* part = a_part ? a : b;
    const int wheel = vehicle.wheelIndex(part);
    for (int c = 0; c < mf->getNumContacts(); ++c) {
      const btManifoldPoint& p = mf->getContactPoint(c);
      if (p.getDistance() > kTouchDistance) continue;
      if (wheel >= 0) {
        s.wheel_load[wheel] += p.getAppliedImpulse() * inv_dt;
      } else {
        s.chassis_contact = true;
        // normal on B points from B to A; turn it into "pushing the chassis"
        Eigen::Vector3d n = toEigen(p.m_normalWorldOnB);
        if (!a_part) n = -n;
        // supported (normal points up in the world) on a face that is not the belly: lying on
        // its side or roof; a bumper against a wall (horizontal normal) is a collision, not a tip
        if (n.z() > kSupportCos && n.dot(chassis_up) < belly_cos) s.chassis_upset = true;
      }
    }
  }
  const double weight = vehicle.def().mass * world.gravity().norm();
  for (int i = 0; i < Vehicle::kWheels; ++i)
    s.wheel_contact[i] = s.wheel_load[i] > def_.contact_load_fraction * weight;
  const double left = s.wheel_load[0] + s.wheel_load[2], right = s.wheel_load[1] + s.wheel_load[3];
  s.ltr = left + right > 0 ? (right - left) / (right + left) : 0.0;

  max_roll_ = std::max(max_roll_, std::abs(s.roll));
  max_pitch_ = std::max(max_pitch_, std::abs(s.pitch));
  max_ltr_ = std::max(max_ltr_, std::abs(s.ltr));
  last_ = s;
  history_.push_back({s.t, s.position.x(), s.position.y(), std::abs(vehicle.applied().v)});
  while (!history_.empty() && history_.front().t < s.t - def_.stuck_window_s) history_.pop_front();
  if (!outcome_) decide(vehicle);
  return last_;
}

void Monitor::decide(const Vehicle& vehicle) {
  const VehicleSample& s = last_;
  // physics error: NaN or runaway
  const Eigen::Vector3d v = vehicle.linearVelocity(), w = vehicle.angularVelocity();
  if (!s.position.allFinite() || !v.allFinite() || !w.allFinite()) {
    setOutcome(Outcome::physics_error, "non-finite vehicle state");
    return;
  }
  if (v.norm() > def_.max_linear_speed || w.norm() > def_.max_angular_speed) {
    setOutcome(Outcome::physics_error, "runaway velocity");
    return;
  }
  // rule 1: attitude beyond limits
  const double roll = std::abs(s.roll) * kRadToDeg, pitch = std::abs(s.pitch) * kRadToDeg;
  const bool tilted = roll > def_.roll_limit_deg || pitch > def_.pitch_limit_deg;
  if (heldFor(tilted, s.t, def_.tilt_hold_s, tilt_since_)) {
    setOutcome(Outcome::tipped, roll > def_.roll_limit_deg
                                    ? fmt("roll", roll, def_.roll_limit_deg, def_.tilt_hold_s)
                                    : fmt("pitch", pitch, def_.pitch_limit_deg, def_.tilt_hold_s));
    return;
  }
  // rule 2: two wheels of a side or an end unloaded while tilted
  const auto& c = s.wheel_contact;
  const bool side_lift = (!c[0] && !c[2]) || (!c[1] && !c[3]);
  const bool end_lift = (!c[0] && !c[1]) || (!c[2] && !c[3]);
  const bool any_contact = c[0] || c[1] || c[2] || c[3];
  const bool lifted = any_contact && ((side_lift && roll > def_.lift_min_tilt_deg) ||
                                      (end_lift && pitch > def_.lift_min_tilt_deg));
  if (heldFor(lifted, s.t, def_.lift_hold_s, lift_since_)) {
    setOutcome(Outcome::tipped, side_lift ? fmt("side wheels lifted at roll", roll,
                                                def_.lift_min_tilt_deg, def_.lift_hold_s)
                                          : fmt("end wheels lifted at pitch", pitch,
                                                def_.lift_min_tilt_deg, def_.lift_hold_s));
    return;
  }
  // rule 3: chassis on its side or roof
  if (heldFor(s.chassis_upset, s.t, def_.chassis_hold_s, upset_since_)) {
    setOutcome(Outcome::tipped, "chassis side/roof contact with the ground");
    return;
  }
  // fell off the terrain
  if (bounds_) {
    const auto& [lo, hi] = *bounds_;
    const Eigen::Vector3d p = s.position;
    if (p.x() < lo.x() || p.y() < lo.y() || p.x() > hi.x() || p.y() > hi.y() ||
        p.z() < lo.z() - def_.fall_margin_m) {
      setOutcome(Outcome::fell_off, "left the terrain bounds");
      return;
    }
  }
  // stuck: commanding motion over a full window without getting anywhere
  if (!history_.empty() && s.t - history_.front().t >= def_.stuck_window_s - 1e-9) {
    double cmd = 0;
    for (const auto& h : history_) cmd += h.cmd;
    cmd /= static_cast<double>(history_.size());
    // the farthest the vehicle got from where the window starts: a turn on the spot followed by
    // driving back past the start point is motion, rocking in place is not
    const Track& from = history_.front();
    double moved = std::hypot(s.position.x() - from.x, s.position.y() - from.y);
    if (cmd > def_.stuck_min_command && moved < def_.stuck_distance_m)
      for (const Track& h : history_)
        moved = std::max(moved, std::hypot(h.x - from.x, h.y - from.y));
    if (cmd > def_.stuck_min_command && moved < def_.stuck_distance_m) {
      std::ostringstream r;
      r.precision(3);
      r << "got no farther than " << moved << " m in " << def_.stuck_window_s
        << " s while commanded " << cmd << " m/s";
      setOutcome(Outcome::stuck, r.str());
    }
  }
}

void Monitor::setOutcome(Outcome o, std::string reason) {
  outcome_ = o;
  reason_ = std::move(reason);
  outcome_time_ = last_.t;
}

}  // namespace hapsim::engine
