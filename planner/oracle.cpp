#include "planner/oracle.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>

#include "planner/feasibility.h"

namespace hapsim::planner {
namespace {

// the 16-connected lattice: 4 axis moves, 4 diagonals, 8 knight moves
constexpr int kMoves = 16;
constexpr int kDx[kMoves] = {1, -1, 0, 0, 1, 1, -1, -1, 2, 2, -2, -2, 1, 1, -1, -1};
constexpr int kDy[kMoves] = {0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 2, -2, 2, -2};
// waypoints a shortcut may skip at once: bounds its checks per waypoint
constexpr std::size_t kShortcutWindow = 48;
// a waypoint this close to the robot counts as passed (m)
constexpr double kPassRadius = 0.3;
// the oracle's full path in the pictures
constexpr Color kOracleColor{0.10f, 0.90f, 0.90f, 0.9f};

struct Open {
  double f;
  std::int32_t cell;
  // a min-heap on f, ties by the lower cell index (deterministic)
  bool operator<(const Open& o) const { return f != o.f ? f > o.f : cell > o.cell; }
};

// distance from p to segment a-b and the parameter of its projection
double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       double* t_out) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 0.0 ? (p - a).dot(ab) / l2 : 0.0;
  if (t_out) *t_out = t;
  t = std::clamp(t, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace

OraclePath shortestFeasiblePath(const MapView& truth, const Eigen::Vector2d& start,
                                const Eigen::Vector2d& goal, double goal_tolerance,
                                const HapParams& p) {
  OraclePath out;
  const int nx = truth.cols(), ny = truth.rows();
  const double res = truth.resolution();
  const Eigen::Vector2i sc = truth.cellOf(start);
  if (sc.x() < 0 || sc.y() < 0 || sc.x() >= nx || sc.y() >= ny || !truth.known(sc.x(), sc.y()))
    return out;
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> g(n, kInf);
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  double step_len[kMoves];
  for (int k = 0; k < kMoves; ++k) step_len[k] = res * std::hypot(kDx[k], kDy[k]);
  // admissible: every lattice edge is as long as the straight line it covers
  auto heuristic = [&](const Eigen::Vector2d& c) {
    return std::max(0.0, (c - goal).norm() - goal_tolerance);
  };

  std::priority_queue<Open> open;
  const std::int32_t s = sc.y() * nx + sc.x();
  g[static_cast<std::size_t>(s)] = 0.0;
  open.push({heuristic(truth.cellCenter(sc.x(), sc.y())), s});
  std::int32_t end = -1;
  while (!open.empty()) {
    const std::int32_t u = open.top().cell;
    open.pop();
    const std::size_t ui = static_cast<std::size_t>(u);
    if (closed[ui]) continue;
    closed[ui] = 1;
    ++out.expanded;
    const int ux = u % nx, uy = u / nx;
    const Eigen::Vector2d cu = truth.cellCenter(ux, uy);
    if ((cu - goal).norm() <= goal_tolerance) {
      end = u;
      break;
    }
    for (int k = 0; k < kMoves; ++k) {
      const int vx = ux + kDx[k], vy = uy + kDy[k];
      if (vx < 0 || vy < 0 || vx >= nx || vy >= ny) continue;
      const std::int32_t v = vy * nx + vx;
      const std::size_t vi = static_cast<std::size_t>(v);
      if (closed[vi]) continue;
      const double nd = g[ui] + step_len[k];
      if (nd >= g[vi] || !truth.known(vx, vy)) continue;
      const Eigen::Vector2d cv = truth.cellCenter(vx, vy);
      ++out.edge_checks;
      if (!checkEdge(truth, cu, cv, p).ok()) continue;
      g[vi] = nd;
      parent[vi] = u;
      open.push({nd + heuristic(cv), v});
    }
  }
  if (end < 0) return out;

  // the lattice path, start first
  std::vector<Eigen::Vector2d> lattice;
  for (std::int32_t c = end; c >= 0; c = parent[static_cast<std::size_t>(c)])
    lattice.push_back(truth.cellCenter(c % nx, c / nx));
  lattice.push_back(start);
  std::reverse(lattice.begin(), lattice.end());
  for (std::size_t i = 1; i < lattice.size(); ++i)
    out.lattice_length_m += (lattice[i] - lattice[i - 1]).norm();

  // greedy shortcut: from each kept point the farthest point ahead reachable in a feasible
  // straight leg; the next lattice point when none is (the lattice legs passed already, the
  // start's leg to its own cell centre is kept unchecked)
  out.waypoints.push_back(lattice.front());
  std::size_t i = 0;
  while (i + 1 < lattice.size()) {
    std::size_t j = std::min(lattice.size() - 1, i + kShortcutWindow);
    for (; j > i + 1; --j) {
      const int cells = static_cast<int>(std::ceil((lattice[j] - lattice[i]).norm() / res));
      ++out.edge_checks;
      if (checkEdge(truth, lattice[i], lattice[j], p, cells).ok()) break;
    }
    out.waypoints.push_back(lattice[j]);
    i = j;
  }
  for (std::size_t k = 1; k < out.waypoints.size(); ++k)
    out.length_m += (out.waypoints[k] - out.waypoints[k - 1]).norm();
  out.found = true;
  return out;
}

OraclePlanner::OraclePlanner(const HapParams& params) : params_(params) { params_.validate(); }

Plan OraclePlanner::tick(const MapView& map, const Pose2& pose, const Eigen::Vector2d& goal,
                         const Budget& budget, Rng& rng) {
  (void)map;  // it plans on the truth alone
  (void)budget;
  (void)rng;
  if (!truth_) throw std::logic_error("OraclePlanner::tick before setGroundTruth");
  Plan plan;
  plan.stats.tick = ++tick_;
  plan.closest_approach = (pose.xy - goal).norm();
  if ((pose.xy - goal).norm() <= params_.goal_tolerance) {
    plan.status = PlanStatus::reached;
    plan.path.push_back({pose.xy.x(), pose.xy.y(), truth_->heightAt(pose.xy)});
    return plan;
  }
  bool replan = !(goal == goal_) || !path_.found;
  if (!replan) {
    // drop the waypoints passed; plan again when the robot strays from the path
    const std::vector<Eigen::Vector2d>& w = path_.waypoints;
    while (next_ + 1 < w.size()) {
      double t = 0.0;
      segmentDistance(pose.xy, w[next_ - 1], w[next_], &t);
      if (t < 1.0 && (pose.xy - w[next_]).norm() > kPassRadius) break;
      ++next_;
    }
    replan = segmentDistance(pose.xy, w[next_ - 1], w[next_], nullptr) > kReplanDistance;
  }
  if (replan) {
    const bool first = !(goal == goal_);
    goal_ = goal;
    path_ = shortestFeasiblePath(*truth_, pose.xy, goal, params_.goal_tolerance, params_);
    next_ = 1;
    ++plans_;
    plan.stats.edge_checks = static_cast<int>(std::min<std::size_t>(path_.edge_checks, 1u << 30));
    plan.stats.iterations = static_cast<int>(std::min<std::size_t>(path_.expanded, 1u << 30));
    if (!path_.found && first)
      plan.events.push_back({PlanEventType::unreachable, SubgoalKind::none, goal, 0.0});
  }
  if (!path_.found) {
    plan.status = PlanStatus::unreachable;
    plan.unreachable = UnreachableReason::no_frontier;
    return plan;
  }
  plan.status = PlanStatus::navigating;
  plan.subgoal = {SubgoalKind::goal, goal, 0.0, 0xFFFFFFFFu};
  plan.path.push_back({pose.xy.x(), pose.xy.y(), truth_->heightAt(pose.xy)});
  for (std::size_t k = next_; k < path_.waypoints.size(); ++k) {
    const Eigen::Vector2d& q = path_.waypoints[k];
    plan.path.push_back({q.x(), q.y(), truth_->heightAt(q)});
  }
  plan.stats.bytes = path_.waypoints.capacity() * sizeof(Eigen::Vector2d) + sizeof(*this);
  plan.stats.other_bytes = plan.stats.bytes;
  return plan;
}

void OraclePlanner::draw(const Plan& plan, DrawList& out, const MapView* map) const {
  (void)map;
  if (path_.found && truth_) {
    Polyline line{{}, kOracleColor, 2.0f, false, "path"};
    for (const Eigen::Vector2d& q : path_.waypoints) {
      const double z = truth_->heightAt(q);
      line.points.push_back({q.x(), q.y(), std::isfinite(z) ? z : 0.0});
    }
    out.polylines.push_back(std::move(line));
  }
  drawPath(plan, out);
  drawSubgoal(plan, out);
}

}  // namespace hapsim::planner
