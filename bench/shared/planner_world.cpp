#include "bench/shared/planner_world.h"

#include <algorithm>
#include <cmath>

namespace hapsim::bench {
namespace {
// the fence is this thick (m), wider than the ∇ circle
constexpr double kBorder = 1.0;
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

void World::fence() {
  const int border = static_cast<int>(std::lround(kBorder / truth.resolution()));
  for (int iy = 0; iy < truth.rows(); ++iy)
    for (int ix = 0; ix < truth.cols(); ++ix) {
      const bool edge =
          ix < border || iy < border || ix >= truth.cols() - border || iy >= truth.rows() - border;
      if (!edge) continue;
      const float h = truth.height(ix, iy);
      truth.set(ix, iy, (std::isnan(h) ? 0.0f : h) + kWallHeight);
      blocked[static_cast<std::size_t>(iy) * truth.cols() + ix] = 1;
    }
}

World hillsWorld(double length) {
  const int cols = static_cast<int>(std::ceil((length + 16.0) / kWorldRes));
  World w("hills", cols, 160, kWorldRes);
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
  w.fence();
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

int WeaveDrive::ticks(double length) {
  return static_cast<int>(std::lround(length / (kSpeed * kTickS)));
}

double WeaveDrive::distanceAt(int t) { return std::max(0, t) * kSpeed * kTickS; }

planner::Pose2 WeaveDrive::poseAt(const World& w, double s) {
  const double y = w.start.y() + kWeaveAmp * std::sin(s / kWeaveLength);
  const double dy = kWeaveAmp / kWeaveLength * std::cos(s / kWeaveLength);
  return {{w.start.x() + s, y}, std::atan(dy)};
}

}  // namespace hapsim::bench
