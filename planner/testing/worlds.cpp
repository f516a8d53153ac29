#include "planner/testing/worlds.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "planner/hap_planner.h"

namespace hapsim::planner::testing {
namespace {
constexpr double kRes = 0.1;         // world cell size (m)
constexpr float kWallHeight = 1.0f;  // m
// every world is fenced by a wall this thick (m), wider than the ∇ circle, so the world's edge is
// a known obstacle rather than an endless frontier
constexpr double kBorder = 1.0;

void fence(World& w) {
  const int border = static_cast<int>(std::lround(kBorder / w.truth.resolution()));
  for (int iy = 0; iy < w.truth.rows(); ++iy)
    for (int ix = 0; ix < w.truth.cols(); ++ix) {
      const bool edge = ix < border || iy < border || ix >= w.truth.cols() - border ||
                        iy >= w.truth.rows() - border;
      if (!edge) continue;
      const float h = w.truth.height(ix, iy);
      w.truth.set(ix, iy, (std::isnan(h) ? 0.0f : h) + kWallHeight);
      w.blocked[static_cast<std::size_t>(iy) * w.truth.cols() + ix] = 1;
    }
}
}  // namespace

World::World(std::string n, int cols, int rows, double res)
    : name(std::move(n)),
      truth(cols, rows, res, {0.0, 0.0}),
      blocked(static_cast<std::size_t>(cols) * rows, 0) {
  truth.fill([](const Eigen::Vector2d&) { return 0.0; });
}

bool World::isBlocked(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = truth.cellOf(p);
  if (c.x() < 0 || c.y() < 0 || c.x() >= truth.cols() || c.y() >= truth.rows()) return true;
  return blocked[static_cast<std::size_t>(c.y()) * truth.cols() + c.x()] != 0;
}

void World::block(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, float h) {
  for (int iy = 0; iy < truth.rows(); ++iy)
    for (int ix = 0; ix < truth.cols(); ++ix) {
      const Eigen::Vector2d c = truth.cellCenter(ix, iy);
      if (c.x() < lo.x() || c.y() < lo.y() || c.x() > hi.x() || c.y() > hi.y()) continue;
      truth.set(ix, iy, h);
      blocked[static_cast<std::size_t>(iy) * truth.cols() + ix] = 1;
    }
}

World flatWorld() {
  World w("flat", 240, 120, kRes);
  w.start = {3.0, 6.0};
  w.goal = {21.0, 6.0};
  fence(w);
  return w;
}

World rampWorld() {
  World w("ramp", 240, 120, kRes);
  const double slope = std::tan(degToRad(12.0));
  w.truth.fill([&](const Eigen::Vector2d& p) {
    return std::clamp(p.x() - 8.0, 0.0, 6.0) * slope;  // ramp from x = 8 to 14 m
  });
  w.start = {3.0, 6.0};
  w.goal = {21.0, 6.0};
  fence(w);
  return w;
}

World wallWorld() {
  World w("wall", 240, 160, kRes);
  w.block({12.0, -1.0}, {12.3, 11.0}, kWallHeight);  // gap for y > 11 m
  w.start = {4.0, 5.0};
  w.goal = {20.0, 5.0};
  fence(w);
  return w;
}

World holeWorld() {
  World w("hole", 240, 140, kRes);
  w.block({9.0, 4.0}, {15.0, 10.0}, GridMap::kUnknown);
  w.start = {3.0, 7.0};
  w.goal = {21.0, 7.0};
  fence(w);
  return w;
}

World deadEndWorld() {
  World w("dead_end", 320, 220, kRes);
  // corridor interior y in [8, 12], x in [6, 20]; walls 0.3 m thick; open to the west
  w.block({6.0, 12.0}, {20.3, 12.3}, kWallHeight);
  w.block({6.0, 7.7}, {20.3, 8.0}, kWallHeight);
  w.block({20.0, 7.7}, {20.3, 12.3}, kWallHeight);
  w.start = {8.5, 10.0};
  w.goal = {26.0, 10.0};
  fence(w);
  return w;
}

World hillsWorld(double length) {
  const int cols = static_cast<int>(std::ceil((length + 16.0) / kRes));
  World w("hills", cols, 160, kRes);
  w.truth.fill([](const Eigen::Vector2d& p) {
    return 0.6 * std::sin(p.x() / 3.1) * std::cos(p.y() / 2.3) + 0.3 * std::sin(p.x() / 1.7 + 1.0);
  });
  // rocks: steep 0.5 m boxes every few metres off the centre line, so hazards appear
  for (double x = 6.0; x < length + 8.0; x += 4.5) {
    const double y = 8.0 + ((static_cast<int>(x) % 3) - 1) * 3.0;
    const Eigen::Vector2d c(x, y);
    const Eigen::Vector2i ci = w.truth.cellOf(c);
    const float h = w.truth.height(ci.x(), ci.y()) + 0.5f;
    w.block(c - Eigen::Vector2d(0.4, 0.4), c + Eigen::Vector2d(0.4, 0.4), h);
  }
  w.start = {6.0, 8.0};
  w.goal = {6.0 + length, 8.0};
  fence(w);
  return w;
}

RevealingMap::RevealingMap(const World& world, double window_m, double sensor_radius)
    : world_(&world),
      res_(world.truth.resolution()),
      n_(static_cast<int>(std::lround(window_m / world.truth.resolution()))),
      sensor_radius_(sensor_radius),
      origin_(world.truth.origin()),
      seen_(world.blocked.size(), 0) {}

void RevealingMap::update(const Eigen::Vector2d& robot) {
  const GridMap& t = world_->truth;
  const Eigen::Vector2i rc = t.cellOf(robot);
  off_x_ = rc.x() - n_ / 2;
  off_y_ = rc.y() - n_ / 2;
  origin_ = t.origin() + res_ * Eigen::Vector2d(off_x_, off_y_);
  const int r = static_cast<int>(std::ceil(sensor_radius_ / res_));
  const double r2 = sensor_radius_ * sensor_radius_;
  for (int iy = std::max(0, rc.y() - r); iy <= std::min(t.rows() - 1, rc.y() + r); ++iy)
    for (int ix = std::max(0, rc.x() - r); ix <= std::min(t.cols() - 1, rc.x() + r); ++ix)
      if ((t.cellCenter(ix, iy) - robot).squaredNorm() <= r2)
        seen_[static_cast<std::size_t>(iy) * t.cols() + ix] = 1;
}

float RevealingMap::height(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= n_ || iy >= n_) return GridMap::kUnknown;
  const GridMap& t = world_->truth;
  const int tx = ix + off_x_, ty = iy + off_y_;
  if (tx < 0 || ty < 0 || tx >= t.cols() || ty >= t.rows()) return GridMap::kUnknown;
  if (!seen_[static_cast<std::size_t>(ty) * t.cols() + tx]) return GridMap::kUnknown;
  return t.height(tx, ty);
}

LoopResult runClosedLoop(const World& world, const HapParams& params,
                         const FollowerParams& follower_params, std::uint64_t seed,
                         const LoopConfig& config,
                         const std::function<void(const Hap&, const Plan&)>& observer) {
  HapPlanner hap("hap", params);
  std::function<void(const Plan&)> see;
  if (observer) see = [&](const Plan& plan) { observer(hap.hap(), plan); };
  return runPlannerLoop(world, hap, params.window_size, follower_params, seed, config, see);
}

LoopResult runPlannerLoop(const World& world, Planner& planner, double window_m,
                          const FollowerParams& follower_params, std::uint64_t seed,
                          const LoopConfig& config,
                          const std::function<void(const Plan&)>& observer) {
  LoopResult out;
  Follower follower(follower_params);
  Rng rng(seed);
  RevealingMap map(world, window_m, config.sensor_radius);
  Pose2 pose{world.start, world.start_yaw};
  double v = 0.0;
  const double h = config.dt / config.substeps;
  out.trajectory.push_back(pose.xy);
  for (int t = 0; t < config.max_ticks; ++t) {
    map.update(pose.xy);
    const Plan plan = planner.tick(map, pose, world.goal, config.budget, rng);
    out.ticks = t + 1;
    out.status = plan.status;
    out.unreachable = plan.unreachable;
    out.last_stats = plan.stats;
    for (const PlanEvent& e : plan.events)
      if (e.type == PlanEventType::subgoal_chosen && e.kind == SubgoalKind::global)
        ++out.global_subgoals;
    if (plan.global) ++out.global_ticks;
    if (observer) observer(plan);
    if (config.invariant_every > 0 && t % config.invariant_every == 0 &&
        out.invariant_error.empty())
      out.invariant_error = planner.checkInvariants();
    if (plan.status == PlanStatus::reached) {
      out.reached = true;
      break;
    }
    if (plan.status == PlanStatus::unreachable) break;
    for (int k = 0; k < config.substeps; ++k) {
      const Command c = follower.command(plan.path, pose, v, h, &map);
      v = c.v;
      pose.yaw = wrapAngle(pose.yaw + c.omega * h);
      const Eigen::Vector2d step = v * h * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
      pose.xy += step;
      out.distance += step.norm();
      out.trajectory.push_back(pose.xy);
      out.entered_blocked = out.entered_blocked || world.isBlocked(pose.xy);
    }
  }
  out.hazards = static_cast<int>(out.last_stats.hazards);
  return out;
}

}  // namespace hapsim::planner::testing
