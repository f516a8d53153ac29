#include "render/picture.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/units.h"
#include "render/chrome.h"
#include "render/colormap.h"
#include "render/style.h"

namespace hapsim::render {
namespace {

using Vec2 = Eigen::Vector2d;
using style::kInk;
using style::kWhite;

// --- hillshade: light from the north-west, 45 degrees up ---
constexpr double kLightAzimuthDeg = 315, kLightAltitudeDeg = 45;
constexpr double kShadeZFactor = 3.0;   // exaggerates relief so gentle hills read
constexpr double kShadeAmbient = 0.35;  // flat ground keeps its colour; slopes go 0.35..1.25
constexpr double kShadeMax = 1.25;

// --- colours ---
constexpr Color kUnknown{0.0f, 0.0f, 0.0f, 0.5f};
constexpr Color kObstacleFill{0.10f, 0.28f, 0.12f, 0.9f};
constexpr Color kObstacleEdge{0.02f, 0.10f, 0.03f, 1.0f};
constexpr Color kSaturatedNode{0.55f, 0.0f, 0.0f, 1.0f};
constexpr Color kTrajectoryUnder{0.0f, 0.0f, 0.0f, 0.55f};
constexpr Color kVehicleFill{1.0f, 1.0f, 1.0f, 0.85f};
constexpr Color kGoalFill{1.0f, 0.84f, 0.0f, 1.0f};

// --- marker sizes (px at 1024) ---
constexpr double kTrajectoryWidth = 3.5, kOutlineWidth = 1.5, kRingWidth = 2.0;
constexpr double kGoalRadius = 13, kGoalInner = 0.42, kStartRadius = 6;
constexpr double kSaturatedNodePx = 5;
constexpr double kMinDotRadius = 1.5;  // px: smaller dots can fall between pixel centres
constexpr double kTextOffset = 5;

Color withAlpha(Color c, float a) {
  c.a = a;
  return c;
}

uint8_t toByte(double v) {
  return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
}

// Planner overlays, trajectory, vehicle, start and goal: what changes from frame to frame.
void overlays(Batch& b, TextPainter& text, const Scene& s, const Layout& L,
              const LayerSet& layers) {
  const double k = L.px_scale;
  auto px = [&](double x) { return std::max(1.0, x * k); };  // a size in px at 1024, scaled
  auto P = [&](const Eigen::Vector3d& p) { return L.toPixel(p.x(), p.y()); };
  auto zColor = [&](double z) {
    return trajectoryColor((z - L.z_range.x()) / (L.z_range.y() - L.z_range.x()));
  };

  // planner overlays: known layers in order, then any others the set names
  std::vector<std::string> order;
  for (const char* n : {"window", "hazards", "graph", "tree", "candidates", "path", "subgoal"})
    order.push_back(n);
  auto collect = [&](const std::string& name) {
    if (std::find(order.begin(), order.end(), name) == order.end()) order.push_back(name);
  };
  for (const auto& i : s.overlays.discs) collect(i.layer);
  for (const auto& i : s.overlays.lines) collect(i.layer);
  for (const auto& i : s.overlays.polylines) collect(i.layer);
  for (const auto& i : s.overlays.points) collect(i.layer);
  for (const auto& i : s.overlays.texts) collect(i.layer);
  for (const std::string& layer : order) {
    if (!layers.has(layer)) continue;
    for (const auto& d : s.overlays.discs) {
      if (d.layer != layer) continue;
      const Vec2 c = P(d.center);
      const double r = d.radius * L.px_per_m;
      if (d.filled) {
        b.disc(c, r, d.color);
        b.ring(c, r, px(1.0), withAlpha(d.color, std::max(d.color.a, 0.9f)));
      } else {
        b.ring(c, r, px(kRingWidth), d.color);
      }
      // a hazard bubble's centre is its saturated node
      if (layer == "hazards")
        b.disc(c, std::max(kMinDotRadius, 0.5 * px(kSaturatedNodePx)), kSaturatedNode);
    }
    for (const auto& l : s.overlays.lines) {
      if (l.layer != layer) continue;
      for (size_t i = 0; i + 1 < l.points.size(); i += 2)
        b.segment(P(l.points[i]), P(l.points[i + 1]), px(l.width_px), l.color);
    }
    for (const auto& l : s.overlays.polylines) {
      if (l.layer != layer) continue;
      std::vector<Vec2> pts;
      for (const auto& p : l.points) pts.push_back(P(p));
      b.polyline(pts, std::vector<Color>(pts.size(), l.color), px(l.width_px), l.closed);
    }
    for (const auto& ps : s.overlays.points) {
      if (ps.layer != layer) continue;
      for (const auto& p : ps.points)
        b.disc(P(p), std::max(kMinDotRadius, 0.5 * px(ps.size_px)), ps.color);
    }
    for (const auto& t : s.overlays.texts) {
      if (t.layer != layer) continue;
      text.draw(t.text, P(t.pos) + Vec2(px(kTextOffset), -px(kTextOffset)), t.size_px * k * 1.2,
                t.color, true);
    }
  }

  if (layers.has("trajectory") && s.trajectory.size() >= 2) {
    std::vector<Vec2> pts;
    std::vector<Color> cols;
    for (const auto& t : s.trajectory) {
      pts.push_back(P(t.p));
      cols.push_back(zColor(t.p.z()));
    }
    b.polyline(pts, std::vector<Color>(pts.size(), kTrajectoryUnder),
               px(kTrajectoryWidth) + 2 * px(1.0), false);
    b.polyline(pts, cols, px(kTrajectoryWidth), false);
  }
  if (layers.has("vehicle") && s.vehicle) {
    const Footprint& f = *s.vehicle;
    const Vec2 ax(std::cos(f.yaw), std::sin(f.yaw)), ay(-ax.y(), ax.x());
    auto corner = [&](double u, double v) {
      const Vec2 w = f.xy + u * 0.5 * f.length * ax + v * 0.5 * f.width * ay;
      return L.toPixel(w.x(), w.y());
    };
    const std::vector<Vec2> box = {corner(1, 1), corner(-1, 1), corner(-1, -1), corner(1, -1)};
    b.triangle(box[0], box[1], box[2], kVehicleFill);
    b.triangle(box[0], box[2], box[3], kVehicleFill);
    b.polyline(box, std::vector<Color>(4, kInk), px(kOutlineWidth), true);
    // heading: a wedge in the front half
    b.triangle(corner(0.9, 0), corner(0.1, 0.6), corner(0.1, -0.6), kInk);
  }
  if (layers.has("start") && s.start) {
    const Vec2 c = P(*s.start);
    b.disc(c, px(kStartRadius), kWhite);
    b.ring(c, px(kStartRadius), px(kOutlineWidth), kInk);
  }
  if (layers.has("goal") && s.goal) {
    const Vec2 c = P(*s.goal);
    const double ro = px(kGoalRadius), ri = ro * kGoalInner;
    std::vector<Vec2> star;
    for (int i = 0; i < 10; ++i) {
      const double a = M_PI / 2 + i * M_PI / 5;  // first tip points up
      const double r = i % 2 == 0 ? ro : ri;
      star.push_back(c + r * Vec2(std::cos(a), -std::sin(a)));
    }
    for (int i = 0; i < 10; ++i) b.triangle(c, star[i], star[(i + 1) % 10], kGoalFill);
    b.polyline(star, std::vector<Color>(10, kInk), px(kOutlineWidth), true);
  }
}

}  // namespace

void buildPicture(Batch& b, TextureSource& textures, const Scene& s, const Layout& L,
                  const LayerSet& layers, Part what) {
  b.clear();
  TextPainter text(b, textures);
  const bool base = what == Part::kAll || what == Part::kBase,
             explored = what == Part::kAll || what == Part::kExplored,
             over = what == Part::kAll || what == Part::kOverlays,
             header_text = what == Part::kAll || what == Part::kHeaderTime;
  const double k = L.px_scale;
  auto px = [&](double x) { return std::max(1.0, x * k); };  // a size in px at 1024, scaled

  if (base && layers.has("terrain") && !s.terrain.empty()) {
    const HeightRaster& r = s.terrain;
    const uint32_t tex = textures.terrain(r, L.z_range);
    // texel centres sit on the samples
    const Vec2 lo = L.toPixel(r.origin.x() - 0.5 * r.dx, r.origin.y() - 0.5 * r.dy);
    const Vec2 hi =
        L.toPixel(r.origin.x() + (r.nx - 0.5) * r.dx, r.origin.y() + (r.ny - 0.5) * r.dy);
    b.texturedRect(Mode::kTextureRgba, tex, lo, hi, {0, 0}, {1, 1}, kWhite);
  }
  if (base && layers.has("obstacles"))
    for (const ObstacleMark& o : s.obstacles) {
      const Vec2 c = L.toPixel(o.xy.x(), o.xy.y());
      const double r = std::max(1.5, o.radius * L.px_per_m);
      b.disc(c, r, kObstacleFill);
      b.ring(c, r, px(1.0), kObstacleEdge);
    }
  if (explored && layers.has("explored") && !s.explored.empty()) {
    const MaskRaster& m = s.explored;
    const Vec2 lo = L.toPixel(m.origin.x(), m.origin.y());
    const Vec2 hi = L.toPixel(m.origin.x() + m.nx * m.dx, m.origin.y() + m.ny * m.dy);
    b.texturedRect(Mode::kTextureAlpha, textures.explored(m), lo, hi, {0, 0}, {1, 1}, kUnknown);
  }
  if (what == Part::kBase) fixedChrome(b, text, s, L, layers);
  if (over) overlays(b, text, s, L, layers);
  if (what == Part::kAll) fixedChrome(b, text, s, L, layers);
  if (over) scaleBar(b, text, L, layers);
  if (header_text) headerText(text, s, L, layers);
}

std::vector<uint8_t> terrainTexels(const HeightRaster& r, const Eigen::Vector2d& z_range) {
  std::vector<uint8_t> out(4u * static_cast<size_t>(r.nx) * r.ny, 0);
  const double az = degToRad(kLightAzimuthDeg), alt = degToRad(kLightAltitudeDeg);
  // azimuth is clockwise from north (+y)
  const Eigen::Vector3d light(std::sin(az) * std::cos(alt), std::cos(az) * std::cos(alt),
                              std::sin(alt));
  const double span = std::max(z_range.y() - z_range.x(), 1e-9);
  auto z = [&](int ix, int iy) {
    ix = std::clamp(ix, 0, r.nx - 1);
    iy = std::clamp(iy, 0, r.ny - 1);
    return static_cast<double>(r.at(ix, iy));
  };
  for (int iy = 0; iy < r.ny; ++iy)
    for (int ix = 0; ix < r.nx; ++ix) {
      const double h = z(ix, iy);
      if (!std::isfinite(h)) continue;
      auto finiteOr = [h](double v) { return std::isfinite(v) ? v : h; };
      const double gx = (finiteOr(z(ix + 1, iy)) - finiteOr(z(ix - 1, iy))) / (2 * r.dx);
      const double gy = (finiteOr(z(ix, iy + 1)) - finiteOr(z(ix, iy - 1))) / (2 * r.dy);
      const Eigen::Vector3d n =
          Eigen::Vector3d(-kShadeZFactor * gx, -kShadeZFactor * gy, 1).normalized();
      const double lit = std::max(0.0, n.dot(light)) / light.z();
      const double f = std::clamp(kShadeAmbient + (1 - kShadeAmbient) * lit, 0.0, kShadeMax);
      const Color c = terrainColor((h - z_range.x()) / span);
      uint8_t* px = &out[4 * (static_cast<size_t>(iy) * r.nx + ix)];
      px[0] = toByte(c.r * f);
      px[1] = toByte(c.g * f);
      px[2] = toByte(c.b * f);
      px[3] = 255;
    }
  return out;
}

}  // namespace hapsim::render
