#include "scenarios/validation/edge_plan.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rng.h"
#include "core/units.h"
#include "planner/feasibility.h"

namespace hapsim::scenarios {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// RMS of the strip's heights (centre line and the two side lines) off their least-squares plane
double stripRoughness(const MapView& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const planner::HapParams& p, double half_width) {
  const double length = (b - a).norm();
  const int n = std::max(2, planner::metaSegmentsFor(length, p));
  const Eigen::Vector2d d = (b - a) / length, side(-d.y(), d.x());
  std::vector<Eigen::Vector3d> pts;
  for (double o : {-half_width, 0.0, half_width})
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(i) / n) + o * side;
      const double h = map.heightAt(q);
      if (!std::isnan(h)) pts.emplace_back(q.x() - a.x(), q.y() - a.y(), h);
    }
  if (pts.size() < 3) return NAN;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const auto& q : pts) {
    const Eigen::Vector3d row(1.0, q.x(), q.y());
    m += row * row.transpose();
    rhs += row * q.z();
  }
  const Eigen::Vector3d k = m.ldlt().solve(rhs);
  double ss = 0;
  for (const auto& q : pts) {
    const double r = q.z() - (k[0] + k[1] * q.x() + k[2] * q.y());
    ss += r * r;
  }
  return std::sqrt(ss / static_cast<double>(pts.size()));
}

// index of the bin [edges[i], edges[i+1]) holding x, or -1
int binOf(const std::vector<double>& edges, double x) {
  if (!(x >= edges.front()) || x >= edges.back()) return -1;
  const auto it = std::upper_bound(edges.begin(), edges.end(), x);
  return static_cast<int>(it - edges.begin()) - 1;
}

}  // namespace

EdgePlan planEdges(const ValidateSpec& spec,
                   const std::vector<const ValidationTerrain*>& terrains) {
  const int n_slope = static_cast<int>(spec.slope_bins_deg.size()) - 1;
  const int n_rough = static_cast<int>(spec.roughness_bins.size()) - 1;
  std::vector<std::vector<PlannedEdge>> strata(static_cast<size_t>(n_slope * n_rough));
  const planner::HapParams open = withThresholds(spec.planner.params, kNoSlopeLimit, kInf);
  const double half_width = spec.planner.params.footprint_half_width > 0
                                ? spec.planner.params.footprint_half_width
                                : 0.5 * spec.vehicles.front().width;
  const double behind = spec.sense_from;
  // a start closer than the vehicle's half diagonal to an obstacle's box would spawn it inside
  double clearance = 0;
  for (const engine::VehicleDef& v : spec.vehicles)
    clearance = std::max(clearance, 0.5 * std::hypot(v.length, v.width));
  Rng rng(spec.seed);
  EdgePlan plan;
  for (long long c = 0; c < spec.candidates; ++c) {
    const int ti = static_cast<int>(c % static_cast<long long>(terrains.size()));
    const ValidationTerrain& vt = *terrains[static_cast<size_t>(ti)];
    const Eigen::Vector2d lo = vt.min_xy + Eigen::Vector2d::Constant(spec.margin);
    const Eigen::Vector2d hi = vt.max_xy - Eigen::Vector2d::Constant(spec.margin);
    // the draws happen whether or not the terrain has room, so the sequence is fixed
    const double ux = rng.uniform(), uy = rng.uniform(), u0 = rng.uniform();
    ++plan.candidates_drawn;
    if (!(lo.x() < hi.x() && lo.y() < hi.y())) continue;
    const Eigen::Vector2d a(lo.x() + ux * (hi.x() - lo.x()), lo.y() + uy * (hi.y() - lo.y()));
    const Eigen::AlignedBox2d inner(lo, hi);
    bool blocked = false;
    for (const Eigen::AlignedBox3d& ob : vt.caster->obstacleBoxes())
      blocked = blocked ||
                Eigen::AlignedBox2d(ob.min().head<2>(), ob.max().head<2>()).exteriorDistance(a) <
                    clearance;
    if (blocked) continue;
    for (int k = 0; k < spec.headings; ++k) {
      const double heading =
          std::fmod(2 * M_PI * (u0 + static_cast<double>(k) / spec.headings), 2 * M_PI);
      const Eigen::Vector2d d(std::cos(heading), std::sin(heading));
      const Eigen::Vector2d b = a + spec.length * d;
      if (!inner.contains(b) || !inner.contains(Eigen::Vector2d(a - behind * d))) continue;
      const planner::EdgeCheck chk = planner::checkEdge(*vt.truth, a, b, open);
      if (!chk.ok()) continue;  // not all known: off the ground or over a hole
      PlannedEdge e;
      e.terrain = ti;
      e.a = a;
      e.b = b;
      e.heading = heading;
      e.true_max_slope = chk.max_slope;
      e.true_slope_sum = chk.slope_sum;
      e.roughness = stripRoughness(*vt.truth, a, b, open, half_width);
      e.slope_bin = binOf(spec.slope_bins_deg, std::atan(e.true_max_slope) * kRadToDeg);
      e.roughness_bin = binOf(spec.roughness_bins, e.roughness);
      if (e.slope_bin < 0 || e.roughness_bin < 0) continue;
      strata[static_cast<size_t>(e.slope_bin * n_rough + e.roughness_bin)].push_back(e);
    }
  }
  // one per stratum in turn, in draw order within each
  std::vector<PlannedEdge> picked;
  for (size_t round = 0; static_cast<int>(picked.size()) < spec.count; ++round) {
    bool any = false;
    for (const auto& s : strata) {
      if (round >= s.size()) continue;
      any = true;
      picked.push_back(s[round]);
      if (static_cast<int>(picked.size()) == spec.count) break;
    }
    if (!any) break;
  }
  // grouped by terrain (a worker then loads few terrains), pick order kept within
  std::stable_sort(picked.begin(), picked.end(), [](const PlannedEdge& x, const PlannedEdge& y) {
    return x.terrain < y.terrain;
  });
  for (size_t i = 0; i < picked.size(); ++i) picked[i].id = static_cast<int>(i);
  plan.edges = std::move(picked);
  for (const auto& s : strata) plan.stratum_candidates.push_back(static_cast<int>(s.size()));
  return plan;
}

}  // namespace hapsim::scenarios
