#include "engine/map_fill.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hapsim::engine {

namespace {

// Linear interpolation across the unknown runs of one line of n cells (stride apart in `h`),
// accumulated into sum/count for runs that `fits(a, b, gap)` accepts: a and b the line indices
// of the known cells bounding a run of `gap` unknown cells.
template <class Fits>
void fillLine(const float* h, int n, int stride, const Fits& fits, float* sum,
              unsigned char* count) {
  int last_known = -1;
  for (int i = 0; i < n; ++i) {
    if (std::isnan(h[i * stride])) continue;
    const int gap = i - last_known - 1;
    if (last_known >= 0 && gap > 0 && fits(last_known, i, gap)) {
      const float a = h[last_known * stride], b = h[i * stride];
      for (int k = last_known + 1; k < i; ++k) {
        const float f = static_cast<float>(k - last_known) / static_cast<float>(i - last_known);
        sum[k * stride] += a + (b - a) * f;
        ++count[k * stride];
      }
    }
    last_known = i;
  }
}

// fills along every row, then every column; fits(ax, ay, bx, by, gap) with the cells bounding a
// run decides
template <class Fits>
void fillRowsAndColumns(const MapView& in, const Fits& fits, GridMap& out) {
  const int cols = in.cols(), rows = in.rows();
  if (out.cols() != cols || out.rows() != rows || out.resolution() != in.resolution())
    out = GridMap(cols, rows, in.resolution(), in.origin());
  out.setOrigin(in.origin());
  std::vector<float> h(static_cast<size_t>(cols) * rows);
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) h[static_cast<size_t>(iy) * cols + ix] = in.height(ix, iy);
  std::vector<float> sum(h.size(), 0.0f);
  std::vector<unsigned char> count(h.size(), 0);
  for (int iy = 0; iy < rows; ++iy)
    fillLine(
        &h[static_cast<size_t>(iy) * cols], cols, 1,
        [&](int a, int b, int gap) { return fits(a, iy, b, iy, gap); },
        &sum[static_cast<size_t>(iy) * cols], &count[static_cast<size_t>(iy) * cols]);
  for (int ix = 0; ix < cols; ++ix)
    fillLine(
        &h[ix], rows, cols, [&](int a, int b, int gap) { return fits(ix, a, ix, b, gap); },
        &sum[ix], &count[ix]);
  for (int iy = 0; iy < rows; ++iy)
    for (int ix = 0; ix < cols; ++ix) {
      const size_t i = static_cast<size_t>(iy) * cols + ix;
      out.set(ix, iy, count[i] ? sum[i] / count[i] : h[i]);
    }
}

}  // namespace

void fillGaps(const MapView& in, int max_gap, GridMap& out) {
  fillRowsAndColumns(
      in, [max_gap](int, int, int, int, int gap) { return gap <= max_gap; }, out);
}

void fillGaps(const MapView& in, const GapRule& rule, GridMap& out) {
  const double res = in.resolution();
  const Eigen::Vector2d s = rule.sensor.head<2>();
  auto fits = [&](int ax, int ay, int bx, int by, int gap) {
    if (gap > rule.max_gap) return false;
    const double d = std::max(rule.min_range, std::min((in.cellCenter(ax, ay) - s).norm(),
                                                       (in.cellCenter(bx, by) - s).norm()));
    const double ground = std::min(in.height(ax, ay), in.height(bx, by));
    const double h = std::max(rule.min_height, rule.sensor.z() - ground);
    return gap * res <= rule.step_max * d / h;
  };
  fillRowsAndColumns(in, fits, out);
}

namespace {
// poses closer than this to the last one kept add nothing (m)
constexpr double kHistorySpacing = 0.05;
// a robot that stays round its start long enough to fill the list keeps no blind fill: the
// answer stays on the safe side
constexpr std::size_t kMaxHistoryPoses = 4096;
}  // namespace

void BlindHistory::add(const Eigen::Vector2d& xy) {
  if (expired_) return;
  if (!poses_.empty() && (xy - poses_.back()).norm() < kHistorySpacing) return;
  // two poses more than a diameter apart have no cell within the radius of both
  for (const Eigen::Vector2d& q : poses_)
    if ((xy - q).norm() > 2.0 * radius_) expired_ = true;
  if (poses_.size() >= kMaxHistoryPoses) expired_ = true;
  if (expired_) {
    poses_.clear();
    poses_.shrink_to_fit();
    return;
  }
  poses_.push_back(xy);
}

bool BlindHistory::hidden(const Eigen::Vector2d& p) const {
  if (expired_) return false;
  for (const Eigen::Vector2d& q : poses_)
    if ((p - q).norm() > radius_) return false;
  return true;
}

void fillBlindZone(GridMap& map, const Footing& footing, const BlindZone& zone,
                   const Eigen::AlignedBox2d* area, const BlindHistory* history) {
  const Eigen::Vector2d center = footing.center;
  const double radius = zone.radius;
  const double res = map.resolution(), step = 0.5 * res;
  const Eigen::Vector2i lo = map.cellOf(center - Eigen::Vector2d::Constant(radius));
  const Eigen::Vector2i hi = map.cellOf(center + Eigen::Vector2d::Constant(radius));
  // first known height along center + dir * s for s from s0 towards s1 (sign of the step);
  // `fenced` tells whether the march left the operating area first
  auto march = [&](const Eigen::Vector2d& dir, double s0, double s1, double& s_hit,
                   bool* fenced = nullptr) {
    const double ds = s1 > s0 ? step : -step;
    for (double s = s0; ds > 0 ? s <= s1 : s >= s1; s += ds) {
      const Eigen::Vector2d p = center + dir * s;
      if (fenced && area && !area->contains(p)) {
        s_hit = s;
        *fenced = true;
        return std::nan("");
      }
      const Eigen::Vector2i c = map.cellOf(p);
      const float h = map.height(c.x(), c.y());
      if (!std::isnan(h)) {
        s_hit = s;
        return static_cast<double>(h);
      }
    }
    return std::nan("");
  };
  std::vector<std::pair<Eigen::Vector2i, float>>
      fills;  // applied after the pass: reads see `map` as given
  for (int iy = std::max(lo.y(), 0); iy <= std::min(hi.y(), map.rows() - 1); ++iy)
    for (int ix = std::max(lo.x(), 0); ix <= std::min(hi.x(), map.cols() - 1); ++ix) {
      if (map.known(ix, iy)) continue;
      const Eigen::Vector2d p = map.cellCenter(ix, iy);
      const double d = (p - center).norm();
      if (d > radius || d < 1e-9) continue;
      if (area && !area->contains(p)) continue;
      const Eigen::Vector2d dir = (p - center) / d;
      double s_out = 0, s_in = 0;
      bool fenced = false;
      const double h_out = march(dir, d, zone.ring_radius, s_out, &fenced);
      const bool fence_near = fenced && s_out <= radius;
      if (std::isnan(h_out) && !fence_near) continue;
      if (!fence_near && history && !history->hidden(p)) continue;  // in view before: a shadow
      double h_in = march(dir, d, 0.0, s_in);
      if (std::isnan(h_in)) h_in = footing.heightAt(center), s_in = 0;
      if (s_in > zone.own_radius) continue;  // sensed ground in between: a shadow
      if (fence_near) {
        fills.push_back({{ix, iy}, static_cast<float>(footing.heightAt(p))});
        continue;
      }
      const double f = (d - s_in) / (s_out - s_in);
      fills.push_back({{ix, iy}, static_cast<float>(h_in + (h_out - h_in) * f)});
    }
  for (const auto& [c, h] : fills) map.set(c.x(), c.y(), h);
}

}  // namespace hapsim::engine
