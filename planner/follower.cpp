#include "planner/follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "planner/feasibility.h"

namespace hapsim::planner {
namespace {
// the slope is probed this far ahead of the robot (m): about one robot length
constexpr double kSlopeProbe = 0.8;
// an in-place turn ends when the heading error falls below this fraction of rotate_in_place_angle
constexpr double kRotateExitFraction = 0.5;
// below this curvature (1/m) the curvature limits do not apply
constexpr double kStraight = 1e-6;
// the swept arc is checked as this many chords; a failing arc's look-ahead is halved at most this
// many times
constexpr int kArcChords = 3;
constexpr int kArcTries = 2;
// bisection steps for the look-ahead point pulled back at a corner (1.1 m / 2^12: 0.3 mm)
constexpr int kCornerBisections = 12;

FollowerParams validated(const FollowerParams& p) {
  p.validate();
  return p;
}

// point at arc length s along the polyline (clamped to its ends)
Eigen::Vector2d pointAt(const std::vector<Eigen::Vector3d>& path, double s) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i].head<2>(), b = path[i + 1].head<2>();
    const double len = (b - a).norm();
    if (s <= len) return len > 0.0 ? Eigen::Vector2d(a + (b - a) * (s / len)) : a;
    s -= len;
  }
  return path.back().head<2>();
}

// The pure-pursuit target, as an arc length along the path: walking the path on from arc length
// `s` (the robot's projection), the point where it leaves the circle of `radius` round `c`, else
// the path's end. Where the projection itself lies outside the circle (the robot is far off the
// path), the point `radius` further along the path. A distance measured along the path alone
// lands beside the robot where the path folds back on itself (a root just behind the robot, then
// the branch ahead): the heading error then swings past the in-place-turn angle and the robot
// rocks on the spot.
double pursuitArc(const std::vector<Eigen::Vector3d>& path, double s, const Eigen::Vector2d& c,
                  double radius) {
  if ((pointAt(path, s) - c).norm() >= radius) return s + radius;
  double walked = 0.0;  // arc length to the start of leg i
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    Eigen::Vector2d a = path[i].head<2>();
    const Eigen::Vector2d b = path[i + 1].head<2>();
    const double len = (b - a).norm();
    if (s >= len) {
      s -= len;
      walked += len;
      continue;
    }
    a += (b - a) * (s / len);
    const double from = walked + s;  // arc length of a
    walked += len;
    s = 0.0;
    if ((b - c).norm() < radius) continue;
    // a is inside the circle and b is not: the one crossing of a + t (b - a), t in [0, 1]
    const Eigen::Vector2d d = b - a, f = a - c;
    const double dd = d.squaredNorm(), fd = f.dot(d);
    const double t =
        (-fd + std::sqrt(std::max(0.0, fd * fd - dd * (f.squaredNorm() - radius * radius)))) / dd;
    return from + std::sqrt(dd) * std::clamp(t, 0.0, 1.0);
  }
  return walked;
}

Eigen::Vector2d pursuitPoint(const std::vector<Eigen::Vector3d>& path, double s,
                             const Eigen::Vector2d& c, double radius) {
  return pointAt(path, pursuitArc(path, s, c, radius));
}

// How far the chord from `from` to the path's point at arc length s1 passes from the path's
// vertices between arc lengths s0 and s1: what the body cuts inside a corner there. A vertex
// behind `from` (seen along the chord) is no corner the body drives round: the path from the
// robot may fold back to a tree root just behind it before the branch ahead.
double cornerCut(const std::vector<Eigen::Vector3d>& path, double s0, double s1,
                 const Eigen::Vector2d& from) {
  const Eigen::Vector2d to = pointAt(path, s1);
  double cut = 0.0, s = 0.0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d p = path[i].head<2>();
    s += (p - path[i - 1].head<2>()).norm();
    if (s >= s1) break;
    if (s > s0 && (p - from).dot(to - from) > 0.0)
      cut = std::max(cut, pointSegmentDistance(p, from, to));
  }
  return cut;
}
}  // namespace

Follower::Follower(const FollowerParams& params) : p_(validated(params)) {}

double Follower::slopeAhead(const MapView& map, const Eigen::Vector2d& from,
                            const Eigen::Vector2d& to, double probe) {
  const Eigen::Vector2d d = to - from;
  const double n = d.norm();
  if (n < 1e-9) return 0.0;
  const double h0 = map.heightAt(from);
  const double h1 = map.heightAt(from + d * (probe / n));
  if (std::isnan(h0) || std::isnan(h1)) return 0.0;
  return std::fabs(h1 - h0) / probe;
}

double Follower::unseenAhead(const MapView& map, const std::vector<Eigen::Vector3d>& path,
                             double s_from, double horizon) {
  const double step = map.resolution();
  for (double s = 0.0; s <= horizon; s += step)
    if (std::isnan(map.heightAt(pointAt(path, s_from + s))))
      return std::max(0.0, s - step);  // it may begin just past the last known sample
  return std::numeric_limits<double>::infinity();
}

double Follower::bodyContactAhead(const MapView& map, const std::vector<Eigen::Vector3d>& path,
                                  double s_from, double horizon, const HapParams& p) {
  if (p.body_length <= 0.0) return std::numeric_limits<double>::infinity();
  const double step = map.resolution();
  for (double s = 0.0; s <= horizon; s += step) {
    const Eigen::Vector2d a = pointAt(path, s_from + s), b = pointAt(path, s_from + s + step);
    if ((b - a).norm() < 1e-9) break;  // the path's end
    if (!checkBody(map, a, b, p).ok())
      return s == 0.0 ? std::numeric_limits<double>::infinity() : std::max(0.0, s - step);
  }
  return std::numeric_limits<double>::infinity();
}

bool Follower::discKnown(const MapView& map, const Eigen::Vector2d& c, double radius) {
  const double res = map.resolution();
  if (std::isnan(map.heightAt(c))) return false;
  for (double r = res; r < radius + 0.5 * res; r += res) {
    const int n = std::max(8, static_cast<int>(std::ceil(2.0 * kPi * r / res)));
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * kPi * k / n;
      if (std::isnan(map.heightAt(c + r * Eigen::Vector2d(std::cos(a), std::sin(a))))) return false;
    }
  }
  return true;
}

Command Follower::limit(double v_target, double kappa_or_omega, double dt, bool is_curvature,
                        bool reverse) {
  Command c;
  c.v = std::clamp(v_target, last_v_ - p_.max_decel * dt, last_v_ + p_.max_accel * dt);
  // forward; backing up; or ramping back up to a stop after backing up
  const double lowest = reverse ? -p_.reverse_speed : std::min(0.0, last_v_ + p_.max_accel * dt);
  c.v = std::clamp(c.v, lowest, p_.max_speed);
  last_v_ = c.v;
  // on an arc the turn rate follows the speed actually commanded
  const double omega_target = is_curvature ? c.v * kappa_or_omega : kappa_or_omega;
  c.omega = std::clamp(omega_target, last_omega_ - p_.max_yaw_accel * dt,
                       last_omega_ + p_.max_yaw_accel * dt);
  c.omega = std::clamp(c.omega, -p_.max_yaw_rate, p_.max_yaw_rate);
  last_omega_ = c.omega;
  return c;
}

Command Follower::command(const std::vector<Eigen::Vector3d>& path, const Pose2& pose,
                          double speed_now, double dt, const MapView* map,
                          const Eigen::Vector3d* up_body) {
  std::optional<FencedMap> fenced;  // the map fenced to the operating area, where it reaches it
  if (map && area_ && fenced.emplace(*map, &*area_).fencesAny()) map = &*fenced;
  if (path.size() < 2) {
    rotating_ = false;
    reversed_ = 0.0;
    return limit(0.0, 0.0, dt);
  }

  // project the robot on the path: arc length of the closest point
  double s_proj = 0.0, best = std::numeric_limits<double>::infinity(), s_acc = 0.0, total = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i].head<2>(), b = path[i + 1].head<2>();
    const Eigen::Vector2d ab = b - a;
    const double len = ab.norm();
    const double t = len > 0.0 ? std::clamp((pose.xy - a).dot(ab) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - pose.xy).norm();
    if (d < best) best = d, s_proj = s_acc + t * len;
    s_acc += len;
  }
  total = s_acc;
  const double remaining = std::max(0.0, total - s_proj);
  const Eigen::Vector2d end = path.back().head<2>();
  if (remaining <= p_.stop_distance && (end - pose.xy).norm() <= p_.stop_distance)
    return limit(0.0, 0.0, dt);

  const double look = p_.lookahead_min + p_.lookahead_gain * std::fabs(speed_now);
  double s_target = pursuitArc(path, s_proj, pose.xy, look);
  // a corner: pull the look-ahead point back along the path until the chord to it keeps within
  // max_corner_cut of the path (bisection; the cut shrinks as the point comes back)
  // (a robot already farther off the path than that is held to its own offset: it comes back)
  const double allowed = std::max(p_.max_corner_cut, best);
  const bool corner =
      p_.max_corner_cut > 0.0 && cornerCut(path, s_proj, s_target, pose.xy) > allowed;
  if (corner) {
    double lo = s_proj, hi = s_target;
    for (int k = 0; k < kCornerBisections; ++k) {
      const double mid = 0.5 * (lo + hi);
      (cornerCut(path, s_proj, mid, pose.xy) <= allowed ? lo : hi) = mid;
    }
    s_target = lo;
  }
  Eigen::Vector2d target = pointAt(path, s_target);
  double ld = 0.0, alpha = 0.0;
  auto aim = [&](const Eigen::Vector2d& t, double& dist, double& heading_error) {
    const Eigen::Vector2d to = t - pose.xy;
    dist = std::max(to.norm(), 1e-6);
    heading_error = wrapAngle(std::atan2(to.y(), to.x()) - pose.yaw);
  };
  aim(target, ld, alpha);
  // the arc cuts inside the path's corners: where its sweep fails the edge check (over a rim), a
  // shorter look-ahead whose arc passes hugs the path; where none passes the arc stays as it was
  // (the check may fail on the very ground under the robot, and a robot must not freeze there)
  if (map && edge_params_ && p_.sweep_check && !rotating_ &&
      std::fabs(alpha) <= p_.rotate_in_place_angle &&
      !arcClear(*map, pose, 2.0 * std::sin(alpha) / ld, ld)) {
    double shorter = look;
    for (int k = 0; k < kArcTries; ++k) {
      shorter *= 0.5;
      const Eigen::Vector2d t = pursuitPoint(path, s_proj, pose.xy, shorter);
      double d = 0.0, e = 0.0;
      aim(t, d, e);
      if (std::fabs(e) <= p_.rotate_in_place_angle &&
          arcClear(*map, pose, 2.0 * std::sin(e) / d, d)) {
        target = t, ld = d, alpha = e;
        break;
      }
    }
  }

  // skid steer: turn on the spot beyond rotate_in_place_angle, and keep turning until the
  // heading error is below half of it (hysteresis: alternating between an in-place turn and a
  // tight slow arc at the threshold leaves the vehicle stalled on side slopes)
  if (std::fabs(alpha) > p_.rotate_in_place_angle) rotating_ = true;
  if (rotating_ && std::fabs(alpha) < kRotateExitFraction * p_.rotate_in_place_angle)
    rotating_ = false;
  if (rotating_) return turnInPlace(alpha, pose, dt, map);
  reversed_ = 0.0;

  const double kappa = 2.0 * std::sin(alpha) / ld;  // pure-pursuit arc through the target
  double v = p_.max_speed;
  if (std::fabs(kappa) > kStraight) {
    v = std::min(v, std::sqrt(p_.max_lat_accel / std::fabs(kappa)));
    v = std::min(v, p_.max_yaw_rate / std::fabs(kappa));
  }
  if (map) {
    const double slope = slopeAhead(*map, pose.xy, target, kSlopeProbe);
    const double f = std::min(1.0, slope / p_.slope_full_slow);
    v *= 1.0 - (1.0 - p_.slope_speed_min_ratio) * f;
  }
  if (tip_ && up_body && p_.energy_speed_ratio > 0.0)
    v = std::min(v, p_.energy_speed_ratio * energySpeed(*tip_, *up_body));
  v = std::min(v, std::sqrt(2.0 * p_.max_decel * remaining));  // stop at the end
  const bool body = edge_params_ && edge_params_->body_length > 0.0 && p_.stop_before_body_contact;
  if (map && (p_.stop_before_unseen || body)) {
    const double front = tip_ ? tip_->front_lever : 0.0;
    const double horizon =
        std::min(remaining, front + 0.5 * p_.max_speed * p_.max_speed / p_.max_decel + 0.5);
    // how far the robot's centre may go on: its front wheels short of unknown ground, its body
    // short of the first place where it would touch the ground
    double gap = std::numeric_limits<double>::infinity();
    if (p_.stop_before_unseen)
      gap = std::max(0.0, unseenAhead(*map, path, s_proj, horizon) - front);
    if (body) gap = std::min(gap, bodyContactAhead(*map, path, s_proj, horizon, *edge_params_));
    // the speed whose braking at max_decel, one command per dt, ends within the gap:
    // v^2 / (2 a) + v dt / 2 <= gap
    const double half = 0.5 * p_.max_decel * dt;
    v = std::min(v, std::sqrt(half * half + 2.0 * p_.max_decel * gap) - half);
  }
  return limit(v, kappa, dt, true);
}

double Follower::energySpeed(const TipGeometry& g, const Eigen::Vector3d& up_body) {
  const Eigen::Vector3d up = up_body.normalized();
  // one support edge, in the plane across it (u: away from the vehicle, w: the vehicle's up): the
  // centre of mass sits at (-lever, com_height) from the edge, the world's up at (up_u, up_w)
  auto edge = [&](double lever, double up_u, double up_w) {
    const double across = std::hypot(up_u, up_w);  // gravity's share across this edge
    if (across <= 0.0) return 0.0;
    const double reach = std::hypot(lever, g.com_height);
    // angle from the vertical through the edge to the centre of mass, positive while inside
    const double phi =
        std::atan2(up_u * g.com_height + up_w * lever, up_w * g.com_height - up_u * lever);
    if (phi <= 0.0) return 0.0;
    return 2.0 * g.gravity * across * reach * (1.0 - std::cos(phi));
  };
  const double e =
      std::min({edge(g.front_lever, up.x(), up.z()), edge(g.rear_lever, -up.x(), up.z()),
                edge(g.lateral_lever, up.y(), up.z()), edge(g.lateral_lever, -up.y(), up.z())});
  return std::sqrt(std::max(0.0, e));
}

bool Follower::arcClear(const MapView& map, const Pose2& pose, double kappa, double chord) const {
  // points along the arc of curvature kappa from the pose, out to the look-ahead chord's length
  const double len =
      std::fabs(kappa) > kStraight
          ? 2.0 * std::asin(std::min(1.0, 0.5 * chord * std::fabs(kappa))) / std::fabs(kappa)
          : chord;
  Eigen::Vector2d a = pose.xy;
  for (int i = 1; i <= kArcChords; ++i) {
    const double s = len * i / kArcChords;
    const double yaw = pose.yaw + kappa * s;
    const Eigen::Vector2d b =
        std::fabs(kappa) > kStraight
            ? Eigen::Vector2d(pose.xy + Eigen::Vector2d(std::sin(yaw) - std::sin(pose.yaw),
                                                        std::cos(pose.yaw) - std::cos(yaw)) /
                                            kappa)
            : Eigen::Vector2d(pose.xy +
                              s * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw)));
    if (!checkEdge(map, a, b, *edge_params_).ok()) return false;
    a = b;
  }
  return true;
}

Command Follower::turnInPlace(double alpha, const Pose2& pose, double dt, const MapView* map) {
  // a turn sweeps the body's half diagonal: where that disc holds unknown cells (the unseen side
  // of a rim), back up until it is known, then turn. Behind the robot lies ground it came over,
  // except at the start and after turns: the line back (the rest of max_reverse, plus the disc
  // for the rear of the body) must be known and, with an edge check, feasible; a start beside a
  // drop-off otherwise backs over it.
  const Eigen::Vector2d heading(std::cos(pose.yaw), std::sin(pose.yaw));
  const bool check = map && p_.turn_check_radius > 0.0 && reversed_ < p_.max_reverse;
  auto backClear = [&]() {
    if (!discKnown(*map, pose.xy - heading * p_.turn_check_radius, p_.turn_check_radius))
      return false;
    if (!edge_params_) return true;
    const double back = p_.max_reverse - reversed_ + p_.turn_check_radius;
    return checkEdge(*map, pose.xy, pose.xy - heading * back, *edge_params_).ok();
  };
  if (check && !discKnown(*map, pose.xy, p_.turn_check_radius) && backClear()) {
    const Command c = limit(-p_.reverse_speed, 0.0, dt, false, true);
    reversed_ += std::fabs(c.v) * dt;
    return c;
  }
  return limit(0.0, alpha > 0 ? p_.max_yaw_rate : -p_.max_yaw_rate, dt);
}

}  // namespace hapsim::planner
