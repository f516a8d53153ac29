#include "planner/feasibility.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hapsim::planner {
namespace {
// an edge this short has no slope to judge (m)
constexpr double kMinEdgeLength = 1e-9;
// stack buffer for heights; longer edges fall back to the heap
constexpr int kStackSamples = 256;

// heights of three lines of `count` samples each: on the stack up to kStackSamples + 1 per line
class ThreeLines {
 public:
  explicit ThreeLines(std::size_t count) {
    if (count > kStackSamples + 1) {
      heap_.resize(3 * count);
      h_ = heap_.data();
    }
  }
  ThreeLines(const ThreeLines&) = delete;
  ThreeLines& operator=(const ThreeLines&) = delete;
  double* data() { return h_; }

 private:
  double stack_[3 * (kStackSamples + 1)];
  std::vector<double> heap_;
  double* h_ = stack_;
};
}  // namespace

int metaSegmentsFor(double length, const HapParams& p) {
  if (p.meta_segment_length > 0.0)
    return std::max(1, static_cast<int>(std::ceil(length / p.meta_segment_length)));
  return p.meta_segments;
}

namespace {

// judges one sampled line: ℓ_i per meta-segment, Σℓ rescaled to the reference count n_ref
EdgeCheck judgeLine(const double* h, int n, int n_ref, double length, const HapParams& p) {
  EdgeCheck out;
  out.segments = n;
  const double dl = length / n;
  double sum = 0.0, climb = 0.0;
  for (int i = 0; i < n; ++i) {
    if (std::isnan(h[i]) || std::isnan(h[i + 1])) {
      if (p.unknown_is_infeasible) {
        out.result = EdgeResult::unknown;
        return out;
      }
      continue;
    }
    const double dh = std::fabs(h[i + 1] - h[i]);
    const double ell = dh / dl;
    out.max_slope = std::max(out.max_slope, ell);
    sum += ell;
    climb += dh;
  }
  out.slope_sum = sum * static_cast<double>(n_ref) / n;
  out.mean_slope = climb / length;
  if (out.max_slope > p.slope_max)
    out.result = EdgeResult::too_steep;
  else if (out.slope_sum > p.slope_sum_max)
    out.result = EdgeResult::too_bumpy;
  return out;
}

}  // namespace

EdgeCheck checkEdge(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const HapParams& p, int min_segments) {
  const double length = (b - a).norm();
  const int n_ref = metaSegmentsFor(length, p);
  const int n = std::max(n_ref, min_segments);
  EdgeCheck out;
  out.segments = n;
  if (!map.contains(a) || !map.contains(b)) {
    out.result = EdgeResult::outside;
    return out;
  }
  if (length < kMinEdgeLength) return out;

  // heights of the centre line, then (with a footprint) the left and right lines
  const bool strip = p.footprint_half_width > 0.0;
  const std::size_t stride = static_cast<std::size_t>(n) + 1;
  ThreeLines lines(stride);
  double* h = lines.data();
  map.sampleSegment(a, b, n, h);
  out = judgeLine(h, n, n_ref, length, p);
  if (!out.ok() || !strip) return out;

  const Eigen::Vector2d d = (b - a) / length;
  const Eigen::Vector2d off = p.footprint_half_width * Eigen::Vector2d(-d.y(), d.x());
  const double w = p.footprint_half_width;
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector2d o = side == 0 ? off : Eigen::Vector2d(-off);
    if (!map.contains(a + o) || !map.contains(b + o)) {
      out.result = EdgeResult::outside;
      return out;
    }
    double* hs = h + (side + 1) * stride;
    map.sampleSegment(a + o, b + o, n, hs);
    const EdgeCheck line = judgeLine(hs, n, n_ref, length, p);
    if (!line.ok()) {
      EdgeCheck fail = line;
      fail.mean_slope = out.mean_slope;
      return fail;
    }
    out.max_slope = std::max(out.max_slope, line.max_slope);
    out.slope_sum = std::max(out.slope_sum, line.slope_sum);
    // across the strip: a wall parallel to the edge shows up only here
    for (int i = 0; i <= n; ++i) {
      const double cross = std::fabs(hs[i] - h[i]) / w;
      out.max_slope = std::max(out.max_slope, cross);
      if (cross > p.slope_max) {
        out.result = EdgeResult::too_steep;
        return out;
      }
    }
  }
  if (p.body_length > 0.0 && !checkBody(map, a, b, p).ok()) out.result = EdgeResult::body_contact;
  return out;
}

bool clearAheadOfEnd(const MapView& map, const Eigen::Vector2d& end, const Eigen::Vector2d& heading,
                     const HapParams& p) {
  return p.node_clearance_ahead <= 0.0 ||
         checkEdge(map, end, end + heading * p.node_clearance_ahead, p).ok();
}

namespace {

// The height (m) of the lowest point of a wheel of radius r resting at arc length s on a line
// sampled every ds from its start (h[0 .. count-1]): the circle sits on the highest of the
// samples within r of s. NaN where one of them is unknown or the wheel runs off the samples.
double wheelBottom(const double* h, int count, double ds, double s, double r) {
  const int lo = static_cast<int>(std::ceil((s - r) / ds - 1e-9));
  const int hi = static_cast<int>(std::floor((s + r) / ds + 1e-9));
  if (lo < 0 || hi >= count) return std::numeric_limits<double>::quiet_NaN();
  double centre = -std::numeric_limits<double>::infinity();
  for (int i = lo; i <= hi; ++i) {
    if (std::isnan(h[i])) return h[i];
    const double u = i * ds - s;
    centre = std::max(centre, h[i] + std::sqrt(std::max(0.0, r * r - u * u)));
  }
  return centre - r;
}

}  // namespace

EdgeCheck checkBody(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    const HapParams& p) {
  EdgeCheck out;
  const double length = (b - a).norm();
  if (p.body_length <= 0.0 || length < kMinEdgeLength) return out;
  const double half_base = 0.5 * p.body_wheelbase, r = p.body_wheel_radius;
  // the lines reach past the edge's ends by what the body and its wheels cover at the ends
  const double ext = std::max(0.5 * p.body_length, half_base + r);
  const int m = static_cast<int>(std::ceil((length + 2.0 * ext) / (0.5 * map.resolution())));
  const double ds = (length + 2.0 * ext) / m;
  const int count = m + 1;
  const Eigen::Vector2d d = (b - a) / length;
  const Eigen::Vector2d start = a - ext * d, end = b + ext * d;
  const Eigen::Vector2d side = 0.5 * p.body_track * Eigen::Vector2d(-d.y(), d.x());
  ThreeLines lines(static_cast<std::size_t>(count));
  double* centre = lines.data();
  double* left = centre + count;
  double* right = left + count;
  map.sampleSegment(start, end, m, centre);
  map.sampleSegment(start + side, end + side, m, left);
  map.sampleSegment(start - side, end - side, m, right);
  const int reach = static_cast<int>(std::floor(0.5 * p.body_length / ds + 1e-9));
  for (int k = 0; k * ds <= length + 1e-9; ++k) {
    const double s = ext + k * ds;  // the station along the lines
    const double rear = 0.5 * (wheelBottom(left, count, ds, s - half_base, r) +
                               wheelBottom(right, count, ds, s - half_base, r));
    const double front = 0.5 * (wheelBottom(left, count, ds, s + half_base, r) +
                                wheelBottom(right, count, ds, s + half_base, r));
    if (std::isnan(rear) || std::isnan(front)) continue;
    const double pitch = (front - rear) / p.body_wheelbase;  // rise per metre along the body
    const int i0 = static_cast<int>(std::lround(s / ds));
    for (int i = std::max(0, i0 - reach); i <= std::min(count - 1, i0 + reach); ++i) {
      if (std::isnan(centre[i])) continue;
      const double underside = 0.5 * (rear + front) + pitch * (i * ds - s) + p.body_clearance;
      if (centre[i] > underside) {
        out.result = EdgeResult::body_contact;
        return out;
      }
    }
  }
  return out;
}

EdgeCheck checkTurnClearance(const MapView& map, const Eigen::Vector2d& c, const HapParams& p,
                             int spokes) {
  EdgeCheck out;
  const double r = p.turn_clearance_radius;
  if (r <= 0.0) return out;
  const int n = std::max(2, static_cast<int>(std::ceil(r / map.resolution())) + 1);
  double h[kStackSamples + 1];
  const int m = std::min(n, kStackSamples);
  HapParams no_sum = p;
  no_sum.slope_sum_max = std::numeric_limits<double>::infinity();
  no_sum.unknown_is_infeasible = false;
  for (int k = 0; k < spokes; ++k) {
    const double a = 2.0 * M_PI * k / spokes;
    const Eigen::Vector2d e = c + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    if (!map.contains(e)) {
      out.result = EdgeResult::outside;
      return out;
    }
    map.sampleSegment(c, e, m, h);
    const EdgeCheck spoke = judgeLine(h, m, m, r, no_sum);
    out.max_slope = std::max(out.max_slope, spoke.max_slope);
    if (!spoke.ok()) {
      out.result = spoke.result;
      return out;
    }
  }
  return out;
}

namespace {

// calls fn(ix, iy, d2) for each map-aligned cell whose centre lies within r (m) of c, d2 the
// squared distance, row by row; stops early when fn returns true
template <class Fn>
void forEachCellWithin(const MapView& map, const Eigen::Vector2d& c, double r, Fn&& fn) {
  const double res = map.resolution();
  const Eigen::Vector2d o = map.origin();
  const int x0 = static_cast<int>(std::floor((c.x() - r - o.x()) / res));
  const int x1 = static_cast<int>(std::floor((c.x() + r - o.x()) / res));
  const int y0 = static_cast<int>(std::floor((c.y() - r - o.y()) / res));
  const int y1 = static_cast<int>(std::floor((c.y() + r - o.y()) / res));
  const double r2 = r * r;
  for (int iy = y0; iy <= y1; ++iy) {
    const double dy = o.y() + (iy + 0.5) * res - c.y();
    for (int ix = x0; ix <= x1; ++ix) {
      const double dx = o.x() + (ix + 0.5) * res - c.x();
      const double d2 = dx * dx + dy * dy;
      if (d2 <= r2 && fn(ix, iy, d2)) return;
    }
  }
}

}  // namespace

double knownFraction(const MapView& map, const Eigen::Vector2d& c, double r, const SeenMask* seen,
                     bool readable) {
  auto cellKnown = [&](int ix, int iy) {
    return map.known(ix, iy) || (seen && seen->seen(map, ix, iy));
  };
  auto isKnown = [&](int ix, int iy) {
    return cellKnown(ix, iy) && (!readable || (cellKnown(ix - 1, iy) && cellKnown(ix + 1, iy) &&
                                               cellKnown(ix, iy - 1) && cellKnown(ix, iy + 1)));
  };
  int total = 0, known = 0;
  forEachCellWithin(map, c, r, [&](int ix, int iy, double) {
    ++total;
    known += isKnown(ix, iy) ? 1 : 0;
    return false;
  });
  if (total == 0) {  // a circle smaller than a cell: judge by the cell under c
    const Eigen::Vector2i cell = map.cellOf(c);
    return isKnown(cell.x(), cell.y()) ? 1.0 : 0.0;
  }
  return static_cast<double>(known) / total;
}

bool dropWithin(const MapView& map, const Eigen::Vector2d& c, double r, double slope) {
  const double h0 = map.heightAt(c);
  if (std::isnan(h0)) return false;
  const double res = map.resolution();
  bool drop = false;
  forEachCellWithin(map, c, r, [&](int ix, int iy, double d2) {
    drop = map.known(ix, iy) && h0 - map.height(ix, iy) > slope * std::max(std::sqrt(d2), res);
    return drop;
  });
  return drop;
}

}  // namespace hapsim::planner
