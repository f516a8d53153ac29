#include "render/layout.h"

#include <algorithm>
#include <cmath>

namespace hapsim::render {
namespace {

using Vec2 = Eigen::Vector2d;

// px of a 1024-high picture unless said otherwise
constexpr double kReferenceHeight = 1024;
constexpr double kUnitPerHeight = 1.0 / 64;  // base size = height / 64
constexpr double kHeaderUnits = 2.0;         // header band height
constexpr double kLegendUnits = 6.0;         // legend panel width
constexpr double kAutoViewPadding = 0.05;    // fraction added around content when no terrain

// zlo..zhi as an elevation range: none when empty (zlo > zhi), widened to 1 m when flat
std::optional<Vec2> elevationSpan(double zlo, double zhi) {
  if (!(zlo <= zhi)) return std::nullopt;
  if (zhi - zlo < 1e-6) zlo -= 0.5, zhi += 0.5;
  return Vec2(zlo, zhi);
}

}  // namespace

Vec2 Layout::toPixel(double x, double y) const {
  return {map_px[0] + (x - view[0]) * px_per_m, map_px[3] - (y - view[1]) * px_per_m};
}

std::optional<Eigen::Vector2d> terrainElevationRange(const HeightRaster& terrain) {
  double zlo = INFINITY, zhi = -INFINITY;
  for (float z : terrain.z)
    if (std::isfinite(z)) zlo = std::min(zlo, double(z)), zhi = std::max(zhi, double(z));
  return elevationSpan(zlo, zhi);
}

Layout Layout::compute(const Scene& s, int width, int height) {
  Layout L;
  L.width = width;
  L.height = height;
  L.unit = height * kUnitPerHeight;
  L.px_scale = height / kReferenceHeight;
  L.header_h = std::round(kHeaderUnits * L.unit);
  L.legend_w = std::round(kLegendUnits * L.unit);

  // elevation range: given, else the terrain's, else the trajectory's
  if (s.z_range) {
    L.z_range = *s.z_range;
  } else if (const std::optional<Vec2> terrain = terrainElevationRange(s.terrain)) {
    L.z_range = *terrain;
  } else {
    double zlo = INFINITY, zhi = -INFINITY;
    for (const auto& p : s.trajectory) zlo = std::min(zlo, p.p.z()), zhi = std::max(zhi, p.p.z());
    L.z_range = elevationSpan(zlo, zhi).value_or(Vec2(0, 1));  // 0..1 when nothing is drawn
  }

  // world rectangle: given, else the terrain extent, else everything drawn plus padding
  Eigen::Vector4d v;
  if (s.view) {
    v = *s.view;
  } else if (!s.terrain.empty()) {
    v = {s.terrain.origin.x(), s.terrain.origin.y(),
         s.terrain.origin.x() + (s.terrain.nx - 1) * s.terrain.dx,
         s.terrain.origin.y() + (s.terrain.ny - 1) * s.terrain.dy};
  } else {
    v = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    auto grow = [&v](double x, double y) {
      v[0] = std::min(v[0], x), v[1] = std::min(v[1], y), v[2] = std::max(v[2], x),
      v[3] = std::max(v[3], y);
    };
    for (const auto& p : s.trajectory) grow(p.p.x(), p.p.y());
    if (s.goal) grow(s.goal->x(), s.goal->y());
    if (s.start) grow(s.start->x(), s.start->y());
    if (!s.explored.empty()) {
      grow(s.explored.origin.x(), s.explored.origin.y());
      grow(s.explored.origin.x() + s.explored.nx * s.explored.dx,
           s.explored.origin.y() + s.explored.ny * s.explored.dy);
    }
    for (const auto& l : s.overlays.lines)
      for (const auto& p : l.points) grow(p.x(), p.y());
    for (const auto& l : s.overlays.polylines)
      for (const auto& p : l.points) grow(p.x(), p.y());
    for (const auto& l : s.overlays.points)
      for (const auto& p : l.points) grow(p.x(), p.y());
    for (const auto& d : s.overlays.discs) {
      grow(d.center.x() - d.radius, d.center.y() - d.radius);
      grow(d.center.x() + d.radius, d.center.y() + d.radius);
    }
    if (!(v[0] <= v[2])) v = {-1, -1, 1, 1};
    const double pad = kAutoViewPadding * std::max({v[2] - v[0], v[3] - v[1], 1.0});
    v += Eigen::Vector4d(-pad, -pad, pad, pad);
  }
  if (v[2] - v[0] < 1e-9) v[0] -= 0.5, v[2] += 0.5;
  if (v[3] - v[1] < 1e-9) v[1] -= 0.5, v[3] += 0.5;

  // fit with equal scale, centred in the map area
  const double aw = width - L.legend_w, ah = height - L.header_h;
  L.px_per_m = std::min(aw / (v[2] - v[0]), ah / (v[3] - v[1]));
  const double mw = (v[2] - v[0]) * L.px_per_m, mh = (v[3] - v[1]) * L.px_per_m;
  const double x0 = 0.5 * (aw - mw), y0 = L.header_h + 0.5 * (ah - mh);
  L.map_px = {x0, y0, x0 + mw, y0 + mh};
  L.view = v;
  return L;
}

std::array<int, 4> mapClip(const Layout& L) {
  const Eigen::Vector4d& m = L.map_px;
  return {static_cast<int>(std::lround(m[0])), static_cast<int>(std::lround(m[1])),
          static_cast<int>(std::lround(m[2])), static_cast<int>(std::lround(m[3]))};
}

}  // namespace hapsim::render
