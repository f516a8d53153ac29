// The renderer's CPU side without a GL context: the layout, the tessellation of shapes into
// triangles, the picture's parts asking for textures, and the frame cache's tile arithmetic.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/chrome.h"
#include "render/frame_cache.h"
#include "render/layout.h"
#include "render/picture.h"
#include "render/tessellate.h"

namespace hapsim::render {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr Color kRed{1, 0, 0, 1};
constexpr double kEps = 1e-4;  // vertices are floats

Vec2 pos(const Vertex& v) { return {v.x, v.y}; }

double distanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}
double distanceToPolyline(const Vec2& p, const std::vector<Vec2>& line, bool closed) {
  double best = INFINITY;
  for (size_t i = 0; i + 1 < line.size(); ++i)
    best = std::min(best, distanceToSegment(p, line[i], line[i + 1]));
  if (closed) best = std::min(best, distanceToSegment(p, line.back(), line.front()));
  return best;
}

// signed area of triangle (a, b, c)
double area(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 u = b - a, v = c - a;
  return 0.5 * (u.x() * v.y() - u.y() * v.x());
}
bool inTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double s0 = area(a, b, p), s1 = area(b, c, p), s2 = area(c, a, p);
  return (s0 >= -1e-9 && s1 >= -1e-9 && s2 >= -1e-9) || (s0 <= 1e-9 && s1 <= 1e-9 && s2 <= 1e-9);
}
// whether one of the batch's kColor triangles holds p
bool covered(const Batch& b, const Vec2& p) {
  for (const Command& c : b.commands()) {
    if (c.mode != Mode::kColor && c.mode != Mode::kCircle) continue;
    for (size_t i = c.first; i + 3 <= c.first + c.count; i += 3) {
      const auto& v = b.vertices();
      if (inTriangle(p, pos(v[i]), pos(v[i + 1]), pos(v[i + 2]))) return true;
    }
  }
  return false;
}
double totalArea(const Batch& b) {
  double sum = 0;
  const auto& v = b.vertices();
  for (size_t i = 0; i + 2 < v.size(); i += 3)
    sum += std::abs(area(pos(v[i]), pos(v[i + 1]), pos(v[i + 2])));
  return sum;
}
double length(const std::vector<Vec2>& line) {
  double sum = 0;
  for (size_t i = 0; i + 1 < line.size(); ++i) sum += (line[i + 1] - line[i]).norm();
  return sum;
}

TEST(Tessellate, StraightPolylineStaysWithinHalfItsWidthAndCoversIt) {
  const std::vector<Vec2> line = {{10, 10}, {40, 10}, {70, 10}, {100, 10}};
  const double w = 6;
  Batch b;
  b.polyline(line, std::vector<Color>(line.size(), kRed), w, false);
  ASSERT_EQ(b.vertices().size(), 3u * 2 * 3);  // two triangles a segment
  for (const Vertex& v : b.vertices())
    EXPECT_LE(distanceToPolyline(pos(v), line, false), 0.5 * w + kEps) << v.x << "," << v.y;
  // the whole band, once: no gaps, no overlaps
  EXPECT_NEAR(totalArea(b), w * length(line), 1e-3);
  for (double x = 10.5; x < 100; x += 3.7)
    for (double y : {10.0 - 0.45 * w, 10.0, 10.0 + 0.45 * w})
      EXPECT_TRUE(covered(b, {x, y})) << x << "," << y;
  EXPECT_FALSE(covered(b, {50, 10 + 0.55 * w}));
}

TEST(Tessellate, MitredPolylineReachesNoFurtherThanItsMitreLimit) {
  // turns of 30, 30 and 90 degrees: all mitred (cos of the half angle >= kMiterMinCos)
  const std::vector<Vec2> line = {{0, 0}, {50, 0}, {93.3, 25}, {118.3, 68.3}, {75, 93.3}};
  const double w = 8, h = 0.5 * w;
  Batch b;
  b.polyline(line, std::vector<Color>(line.size(), kRed), w, false);
  ASSERT_EQ(b.vertices().size(), 4u * 2 * 3) << "a sharp join drew a disc";
  for (const Vertex& v : b.vertices())
    EXPECT_LE(distanceToPolyline(pos(v), line, false), h / kMiterMinCos + kEps);
  // quads that meet on shared mitre edges: the band's area is its width times its length
  EXPECT_NEAR(totalArea(b), w * length(line), 1e-2);
  for (size_t i = 0; i + 1 < line.size(); ++i)
    for (double t = 0.05; t < 1; t += 0.1) {
      const Vec2 p = line[i] + t * (line[i + 1] - line[i]);
      EXPECT_TRUE(covered(b, p)) << "segment " << i << " t " << t;
    }
}

TEST(Tessellate, SharpJoinGetsARoundCapOnlyWhenWide) {
  const std::vector<Vec2> hairpin = {{0, 0}, {50, 0}, {0, 5}};
  Batch wide, thin;
  wide.polyline(hairpin, std::vector<Color>(3, kRed), 6, false);
  thin.polyline(hairpin, std::vector<Color>(3, kRed), kRoundJoinMinPx / 2, false);
  ASSERT_EQ(wide.commands().size(), 2u);
  EXPECT_EQ(wide.commands()[1].mode, Mode::kCircle);
  EXPECT_NEAR(wide.vertices().back().r_out, 3.0, kEps);
  ASSERT_EQ(thin.commands().size(), 1u);
  EXPECT_EQ(thin.commands()[0].mode, Mode::kColor);
}

TEST(Tessellate, ClosePointsAreMergedAndClosedLinesWrap) {
  Batch b;
  // the second point is within kMinPointSpacingPx of the first
  b.polyline({{0, 0}, {0.2, 0}, {30, 0}, {30, 30}, {0, 30}}, std::vector<Color>(5, kRed), 2, true);
  EXPECT_EQ(b.vertices().size(), 4u * 2 * 3);  // four sides, the closing one included
  EXPECT_NEAR(totalArea(b), 2 * 4 * 30, 1e-3);
  Batch none;
  none.polyline({{0, 0}, {0.1, 0.1}}, std::vector<Color>(2, kRed), 2, false);
  EXPECT_TRUE(none.vertices().empty());
}

TEST(Tessellate, DiscQuadCoversTheDiscAndCarriesItsRadii) {
  const Vec2 c(40, 30);
  const double r = 12.5;
  Batch b;
  b.disc(c, r, kRed);
  ASSERT_EQ(b.commands().size(), 1u);
  EXPECT_EQ(b.commands()[0].mode, Mode::kCircle);
  ASSERT_EQ(b.vertices().size(), 6u);
  for (const Vertex& v : b.vertices()) {
    EXPECT_FLOAT_EQ(v.r_out, static_cast<float>(r));
    EXPECT_LT(v.r_in, 0) << "a disc has no inner radius";
    // the shader's offset from the centre is the vertex's
    EXPECT_NEAR(v.u, v.x - c.x(), kEps);
    EXPECT_NEAR(v.v, v.y - c.y(), kEps);
  }
  // every point of the disc and its pixel of coverage ramp lies in the quad
  for (double a = 0; a < 2 * M_PI; a += 0.1)
    for (double d : {0.0, 0.5 * r, r, r + 0.99})
      EXPECT_TRUE(covered(b, c + d * Vec2(std::cos(a), std::sin(a)))) << a << " " << d;
  EXPECT_NEAR(totalArea(b), 4 * (r + 1) * (r + 1), 1e-3);

  Batch ring;
  ring.ring(c, r, 3, kRed);
  EXPECT_FLOAT_EQ(ring.vertices()[0].r_out, static_cast<float>(r + 1.5));
  EXPECT_FLOAT_EQ(ring.vertices()[0].r_in, static_cast<float>(r - 1.5));
  Batch thick;  // a ring wider than its radius is a disc
  thick.ring(c, 1, 4, kRed);
  EXPECT_LT(thick.vertices()[0].r_in, 0);
}

TEST(Tessellate, SegmentAndRectAreTheirShapes) {
  Batch b;
  b.segment({0, 0}, {30, 40}, 4, kRed);
  EXPECT_NEAR(totalArea(b), 4 * 50, 1e-3);
  for (const Vertex& v : b.vertices())
    EXPECT_NEAR(distanceToSegment(pos(v), {0, 0}, {30, 40}), 2, kEps);
  b.clear();
  b.segment({5, 5}, {5, 5}, 4, kRed);  // no length: nothing
  EXPECT_TRUE(b.vertices().empty());
  b.rect({2, 3}, {12, 8}, kRed);
  EXPECT_NEAR(totalArea(b), 50, 1e-9);
  EXPECT_TRUE(covered(b, {7, 5}));
  EXPECT_FALSE(covered(b, {13, 5}));
}

TEST(Tessellate, CommandsGroupRunsOfOneModeAndTexture) {
  Batch b;
  b.rect({0, 0}, {1, 1}, kRed);
  b.segment({0, 0}, {5, 0}, 1, kRed);
  b.disc({0, 0}, 2, kRed);
  b.texturedRect(Mode::kTextureRgba, 7, {0, 0}, {4, 4}, {0, 0}, {1, 1}, kRed);
  b.texturedRect(Mode::kTextureRgba, 7, {4, 0}, {8, 4}, {0, 0}, {1, 1}, kRed);
  b.texturedRect(Mode::kTextureRgba, 9, {0, 0}, {4, 4}, {0, 0}, {1, 1}, kRed);
  const auto& c = b.commands();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].mode, Mode::kColor);
  EXPECT_EQ(c[0].count, 12u);
  EXPECT_EQ(c[1].mode, Mode::kCircle);
  EXPECT_EQ(c[2].texture, 7u);
  EXPECT_EQ(c[2].count, 12u);
  EXPECT_EQ(c[3].texture, 9u);
  size_t next = 0;
  for (const Command& k : c) {
    EXPECT_EQ(k.first, next);
    next += k.count;
  }
  EXPECT_EQ(next, b.vertices().size());
}

// --- layout ---

TEST(Layout, WorldCornersLandOnTheMapCorners) {
  Scene s;
  s.view = Eigen::Vector4d(-30, 10, 50, 40);  // wider than high
  for (const auto& [w, h] : {std::pair{1024, 1024}, std::pair{640, 480}, std::pair{300, 900}}) {
    const Layout L = Layout::compute(s, w, h);
    const Vec2 lo = L.toPixel(-30, 10), hi = L.toPixel(50, 40);
    // +y up on the picture: the world's lower-left is the map's bottom-left
    EXPECT_NEAR(lo.x(), L.map_px[0], 1e-9);
    EXPECT_NEAR(lo.y(), L.map_px[3], 1e-9);
    EXPECT_NEAR(hi.x(), L.map_px[2], 1e-9);
    EXPECT_NEAR(hi.y(), L.map_px[1], 1e-9);
    // equal scale on both axes, the map inside what the header and legend leave
    EXPECT_NEAR((L.map_px[2] - L.map_px[0]) / 80, (L.map_px[3] - L.map_px[1]) / 30, 1e-9);
    EXPECT_GE(L.map_px[0], -1e-9);
    EXPECT_LE(L.map_px[2], w - L.legend_w + 1e-9);
    EXPECT_GE(L.map_px[1], L.header_h - 1e-9);
    EXPECT_LE(L.map_px[3], h + 1e-9);
    // the limiting side fills its room
    const bool width_limits = 80.0 / (w - L.legend_w) > 30.0 / (h - L.header_h);
    if (width_limits)
      EXPECT_NEAR(L.map_px[2] - L.map_px[0], w - L.legend_w, 1e-9);
    else
      EXPECT_NEAR(L.map_px[3] - L.map_px[1], h - L.header_h, 1e-9);
    EXPECT_NEAR(L.px_scale, h / 1024.0, 1e-12);
  }
}

TEST(Layout, ViewDefaultsToTheTerrainElseTheContent) {
  Scene s;
  s.terrain.nx = 11, s.terrain.ny = 6;
  s.terrain.dx = s.terrain.dy = 2;
  s.terrain.origin = {100, 200};
  s.terrain.z.assign(66, 5.0f);
  s.terrain.z[7] = 9.0f;
  Layout L = Layout::compute(s, 512, 512);
  EXPECT_EQ(L.view, Eigen::Vector4d(100, 200, 120, 210));
  EXPECT_EQ(L.z_range, Eigen::Vector2d(5, 9));

  Scene content;
  content.start = Eigen::Vector3d(0, 0, 0);
  content.goal = Eigen::Vector3d(10, 20, 0);
  L = Layout::compute(content, 512, 512);
  // everything drawn, padded by 5 % of the larger side
  EXPECT_NEAR(L.view[0], -1, 1e-9);
  EXPECT_NEAR(L.view[3], 21, 1e-9);
  EXPECT_EQ(L.z_range, Eigen::Vector2d(0, 1));
}

TEST(Layout, MapClipRoundsTheMapArea) {
  Layout L;
  L.map_px = {10.4, 20.5, 99.6, 200.49};
  EXPECT_EQ(mapClip(L), (std::array<int, 4>{10, 21, 100, 200}));
}

// --- the picture's parts, with textures that are only counted ---

struct CountingTextures : TextureSource {
  int terrain_calls = 0, explored_calls = 0, glyph_calls = 0;
  uint32_t terrain(const HeightRaster&, const Eigen::Vector2d&) override {
    ++terrain_calls;
    return 11;
  }
  uint32_t explored(const MaskRaster&) override {
    ++explored_calls;
    return 12;
  }
  const GlyphAtlas* glyphs(int, uint32_t&) override {
    ++glyph_calls;
    return nullptr;  // no font: text draws nothing
  }
};

Scene sceneWithEverything() {
  Scene s;
  s.terrain.nx = s.terrain.ny = 3;
  s.terrain.z.assign(9, 1.0f);
  s.explored.nx = s.explored.ny = 2;
  s.explored.value = {0, 1, 1, 0};
  s.obstacles.push_back({{1, 1}, 0.3});
  s.goal = Eigen::Vector3d(2, 2, 0);
  s.header.scenario = "parts";
  s.header.time_s = 2;
  return s;
}

TEST(Picture, EachPartDrawsOnlyItsLayers) {
  const Scene s = sceneWithEverything();
  const Layout L = Layout::compute(s, 256, 256);
  const LayerSet all;
  Batch b;
  auto textureUses = [&](uint32_t tex) {
    size_t n = 0;
    for (const Command& c : b.commands()) n += c.texture == tex ? c.count : 0;
    return n;
  };
  CountingTextures t;
  buildPicture(b, t, s, L, all, Part::kBase);
  EXPECT_EQ(t.terrain_calls, 1);
  EXPECT_EQ(t.explored_calls, 0);
  EXPECT_EQ(textureUses(11), 6u);
  const size_t base = b.vertices().size();

  buildPicture(b, t, s, L, all, Part::kExplored);
  EXPECT_EQ(t.explored_calls, 1);
  EXPECT_EQ(b.vertices().size(), 6u) << "the explored part is the mask's quad alone";
  EXPECT_EQ(textureUses(12), 6u);

  buildPicture(b, t, s, L, all, Part::kOverlays);
  EXPECT_EQ(t.terrain_calls, 1);
  EXPECT_EQ(textureUses(11) + textureUses(12), 0u);
  const size_t overlays = b.vertices().size();
  EXPECT_GT(overlays, 0u);

  buildPicture(b, t, s, L, all, Part::kAll);
  EXPECT_EQ(t.terrain_calls, 2);
  EXPECT_EQ(b.vertices().size(), base + 6 + overlays) << "the whole is its parts";

  CountingTextures none;
  buildPicture(b, none, s, L, LayerSet::only({}), Part::kAll);
  EXPECT_EQ(none.terrain_calls + none.explored_calls, 0);
  EXPECT_EQ(b.vertices().size(), 4u * 6) << "with no layers: only the four margins";
}

TEST(Picture, MarginsCoverThePictureOutsideTheMap) {
  Scene s;
  s.view = Eigen::Vector4d(0, 0, 10, 30);  // tall: margins left and right of the map
  const Layout L = Layout::compute(s, 400, 300);
  CountingTextures t;
  Batch b;
  buildPicture(b, t, s, L, LayerSet::only({}), Part::kBase);
  const std::array<int, 4> clip = mapClip(L);
  for (int y = 0; y < 300; y += 7)
    for (int x = 0; x < 400; x += 7) {
      const Vec2 p(x + 0.5, y + 0.5);
      const bool in_map = x >= clip[0] && x < clip[2] && y >= clip[1] && y < clip[3];
      EXPECT_EQ(covered(b, p), !in_map) << x << "," << y;
    }
}

TEST(Chrome, NiceStepsAndNumbers) {
  EXPECT_DOUBLE_EQ(niceStep(100, 5), 20);
  EXPECT_DOUBLE_EQ(niceStep(12, 5), 2.5);
  EXPECT_DOUBLE_EQ(niceStep(0.7, 1), 1);
  EXPECT_DOUBLE_EQ(niceStep(3.2, 1), 5);
  EXPECT_EQ(formatNumber(12.5, 0.5), "12.5");
  EXPECT_EQ(formatNumber(40, 20), "40");
  EXPECT_EQ(formatNumber(0.125, 0.001), "0.125");
  EXPECT_EQ(formatNumber(-1e-12, 0.25), "0.0") << "no minus zero";
}

TEST(Terrain, TexelsAreOpaqueWhereTheGroundIsAndClearWhereNot) {
  HeightRaster r;
  r.nx = 3, r.ny = 2;
  r.z = {0, 1, 2, 3, NAN, 5};
  const std::vector<uint8_t> t = terrainTexels(r, {0, 5});
  ASSERT_EQ(t.size(), 4u * 6);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(t[4 * i + 3], i == 4 ? 0 : 255) << i;
}

// --- the frame cache's tiles ---

TEST(FrameCache, NewlyExploredCellMendsOnlyTheTilesAroundIt) {
  Scene s;
  s.view = Eigen::Vector4d(0, 0, 64, 64);
  MaskRaster m;
  m.nx = m.ny = 64;  // a metre a cell
  m.value.assign(64 * 64, 0);
  const Layout L = Layout::compute(s, 320, 320);
  bool whole = false;
  std::vector<std::array<int, 4>> runs = exploredTileRuns(m.value, m, L, 320, 320, whole);
  EXPECT_FALSE(whole);
  EXPECT_TRUE(runs.empty()) << "nothing changed";

  std::vector<uint8_t> drawn = m.value;
  m.value[static_cast<size_t>(30) * 64 + 20] = 1;  // cell (20, 30)
  runs = exploredTileRuns(drawn, m, L, 320, 320, whole);
  ASSERT_FALSE(whole);
  ASSERT_FALSE(runs.empty());
  const Vec2 a = L.toPixel(20, 30), b = L.toPixel(21, 31);
  for (const auto& r : runs) {
    EXPECT_EQ(r[0] % kExploredTilePx, 0);
    EXPECT_EQ(r[1] % kExploredTilePx, 0);
    // every run touches the cell's pixels (with the slack of a pixel and its rounding)
    EXPECT_LE(r[0], std::max(a.x(), b.x()) + 2);
    EXPECT_GE(r[2], std::min(a.x(), b.x()) - 2);
    EXPECT_LE(r[1], std::max(a.y(), b.y()) + 2);
    EXPECT_GE(r[3], std::min(a.y(), b.y()) - 2);
  }
  // and together they hold the whole cell
  for (double x = std::min(a.x(), b.x()); x <= std::max(a.x(), b.x()); x += 0.5)
    for (double y = std::min(a.y(), b.y()); y <= std::max(a.y(), b.y()); y += 0.5)
      EXPECT_TRUE(std::any_of(runs.begin(), runs.end(),
                              [&](const std::array<int, 4>& r) {
                                return x >= r[0] && x <= r[2] && y >= r[1] && y <= r[3];
                              }))
          << x << "," << y;

  // a cell that went back to unknown: the layer is drawn whole
  drawn = m.value;
  m.value[static_cast<size_t>(30) * 64 + 20] = 0;
  runs = exploredTileRuns(drawn, m, L, 320, 320, whole);
  EXPECT_TRUE(whole);
  EXPECT_TRUE(runs.empty());
  // so is one of another size
  whole = false;
  exploredTileRuns(std::vector<uint8_t>(5, 0), m, L, 320, 320, whole);
  EXPECT_TRUE(whole);
}

TEST(FrameCache, ServesOnlyUnsampledPicturesThatAskForIt) {
  RenderOptions o;
  o.frame_cache = true;
  EXPECT_TRUE(FrameCache::serves(o, 0));
  EXPECT_FALSE(FrameCache::serves(o, 4));
  o.frame_cache = false;
  EXPECT_FALSE(FrameCache::serves(o, 0));
}

}  // namespace
}  // namespace hapsim::render
