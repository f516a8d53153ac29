// Renders known scenes headless (Mesa llvmpipe, no DISPLAY) and checks pixels at known places.

#include <gtest/gtest.h>
#include <zlib.h>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>

#include "render/colormap.h"
#include "render/image.h"
#include "render/layers.h"
#include "render/output.h"
#include "render/renderer.h"

namespace hapsim::render {
namespace {

namespace fs = std::filesystem;

constexpr int kSize = 256;

// one context for the whole test program (as a run uses one)
Renderer& renderer() {
  static std::unique_ptr<Renderer> r =
      std::make_unique<Renderer>(::testing::TempDir() + "/mesa-cache");
  return *r;
}

std::array<uint8_t, 3> rgb(const Color& c) {
  auto b = [](float v) { return static_cast<uint8_t>(std::lround(v * 255)); };
  return {b(c.r), b(c.g), b(c.b)};
}

::testing::AssertionResult near(std::array<uint8_t, 3> got, std::array<uint8_t, 3> want,
                                int tol = 3) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(int(got[i]) - int(want[i])) > tol)
      return ::testing::AssertionFailure()
             << "pixel (" << int(got[0]) << "," << int(got[1]) << "," << int(got[2]) << ") != ("
             << int(want[0]) << "," << int(want[1]) << "," << int(want[2]) << ")";
  return ::testing::AssertionSuccess();
}

std::array<uint8_t, 3> at(const Image& img, const Layout& L, double x, double y) {
  const Eigen::Vector2d p = L.toPixel(x, y);
  return img.pixel(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
}

constexpr Color kRed{1, 0, 0, 1}, kGreen{0, 0.8f, 0, 1}, kBlue{0, 0, 1, 1};
const std::array<uint8_t, 3> kBackgroundRgb = {237, 237, 235};  // the renderer's background

Scene knownScene() {
  Scene s;
  s.view = Eigen::Vector4d(-10, -10, 10, 10);
  s.overlays.discs.push_back({{5, 5, 0}, 1.5, kRed, true, "hazards"});
  s.overlays.polylines.push_back({{{-8, -5, 0}, {8, -5, 0}}, kGreen, 24.0f, false, "path"});
  s.overlays.points.push_back({{{-5, 5, 0}}, kBlue, 40.0f, "candidates"});
  return s;
}

RenderOptions options(const std::string& layers = "all") {
  RenderOptions o;
  o.width = o.height = kSize;
  o.msaa_samples = 0;
  o.frame_cache = true;
  o.layers = LayerSet::parse(layers);
  return o;
}

TEST(Layers, ParseAddsRemovesAndRejectsUnknownNames) {
  const LayerSet all = LayerSet::parse("all");
  EXPECT_EQ(all.names().size(), allLayers().size());
  const LayerSet some = LayerSet::parse("all,-tree,-graph");
  EXPECT_FALSE(some.has("tree"));
  EXPECT_FALSE(some.has("graph"));
  EXPECT_TRUE(some.has("terrain"));
  EXPECT_TRUE(LayerSet::parse("terrain,goal").has("goal"));
  EXPECT_FALSE(LayerSet::parse("terrain,goal").has("header"));
  EXPECT_THROW(LayerSet::parse("terrain,trees"), std::invalid_argument);
}

TEST(Layout, FitsTheViewWithEqualScaleBesideHeaderAndLegend) {
  const Layout L = Layout::compute(knownScene(), 1024, 1024);
  EXPECT_DOUBLE_EQ(L.header_h, 32);
  EXPECT_DOUBLE_EQ(L.legend_w, 96);
  // 20 m into min(928, 992) px
  EXPECT_NEAR(L.px_per_m, 928.0 / 20, 1e-9);
  const Eigen::Vector2d lo = L.toPixel(-10, -10), hi = L.toPixel(10, 10);
  EXPECT_NEAR(lo.x(), 0, 1e-9);
  EXPECT_NEAR(hi.x(), 928, 1e-9);
  EXPECT_GT(lo.y(), hi.y());  // +y is up on the picture
  EXPECT_NEAR(hi.y(), 32 + 0.5 * (992 - 928), 1e-9);
}

TEST(Renderer, DrawsAKnownDrawListWhereItBelongs) {
  const Scene s = knownScene();
  const Image img = renderer().render(s, options());
  ASSERT_EQ(img.width, kSize);
  ASSERT_EQ(img.height, kSize);
  const Layout L = Layout::compute(s, kSize, kSize);
  // inside the disc but off its centre (the centre carries the saturated-node dot)
  EXPECT_TRUE(near(at(img, L, 5.9, 5.0), rgb(kRed)));
  EXPECT_TRUE(near(at(img, L, 0.0, -5.0), rgb(kGreen)));
  EXPECT_TRUE(near(at(img, L, -5.0, 5.0), rgb(kBlue)));
  EXPECT_TRUE(near(at(img, L, 0.0, 3.0), kBackgroundRgb));
  // the saturated node: a dark dot at the hazard centre
  const Eigen::Vector2d c = L.toPixel(5.0, 5.0);
  int dark = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const auto p = img.pixel(static_cast<int>(c.x()) + dx, static_cast<int>(c.y()) + dy);
      dark += p[0] < 200 && p[1] == 0 && p[2] == 0;
    }
  EXPECT_GT(dark, 0) << "no saturated-node dot at the hazard centre";
}

TEST(Renderer, SwitchedOffLayersAreNotDrawn) {
  const Scene s = knownScene();
  const Image img = renderer().render(s, options("all,-path,-hazards"));
  const Layout L = Layout::compute(s, kSize, kSize);
  EXPECT_TRUE(near(at(img, L, 0.0, -5.0), kBackgroundRgb));
  EXPECT_TRUE(near(at(img, L, 5.9, 5.0), kBackgroundRgb));
  EXPECT_TRUE(near(at(img, L, -5.0, 5.0), rgb(kBlue)));
}

TEST(Renderer, TerrainIsColouredByElevationAndTrajectoryByItsHeight) {
  Scene s;
  // a flat 20 x 20 m raster, low on the left half, high on the right half
  s.terrain.nx = s.terrain.ny = 21;
  s.terrain.origin = {-10, -10};
  for (int iy = 0; iy < 21; ++iy)
    for (int ix = 0; ix < 21; ++ix) s.terrain.z.push_back(ix < 10 ? 0.0f : 4.0f);
  s.trajectory = {{0, {-8, 8, 0}}, {1, {-2, 8, 0}}};
  const Image img = renderer().render(s, options("terrain,trajectory"));
  const Layout L = Layout::compute(s, kSize, kSize);
  EXPECT_DOUBLE_EQ(L.z_range.x(), 0);
  EXPECT_DOUBLE_EQ(L.z_range.y(), 4);
  // flat ground keeps the colour map's colour (hillshade factor 1 on flat ground)
  EXPECT_TRUE(near(at(img, L, -6, -6), rgb(terrainColor(0.0))));
  EXPECT_TRUE(near(at(img, L, 6, -6), rgb(terrainColor(1.0))));
  EXPECT_TRUE(near(at(img, L, -5, 8), rgb(trajectoryColor(0.0)), 6));
}

TEST(Renderer, HeaderBandCarriesText) {
  Scene s = knownScene();
  s.header.scenario = "test scene";
  s.header.time_s = 12.5;
  s.header.outcome = Outcome::reached;
  const Image img = renderer().render(s, options("header"));
  const Layout L = Layout::compute(s, kSize, kSize);
  int band = 0, other = 0;
  for (int y = 0; y < static_cast<int>(L.header_h); ++y)
    for (int x = 0; x < kSize; ++x) (img.pixel(x, y) == img.pixel(kSize - 1, 0) ? band : other)++;
  EXPECT_GT(band, 0);
  if (renderer().hasFont()) {
    EXPECT_GT(other, 20) << "no text pixels in the header";
  }
}

TEST(Png, WritesAndDecodesAtTheAskedSize) {
  const std::string path = ::testing::TempDir() + "/render_png_test.png";
  RenderOptions o = options();
  o.width = 200;
  o.height = 120;
  const Image img = renderer().render(knownScene(), o);
  writePng(path, img);
  const Image back = readPng(path);
  EXPECT_EQ(back.width, 200);
  EXPECT_EQ(back.height, 120);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_THROW(readPng(::testing::TempDir() + "/no_such.png"), std::runtime_error);
}

#if defined(__x86_64__)
// XINUSE bit 2 (read by XGETBV with ECX = 1): the upper halves of the YMM registers hold state.
// Nullopt where the CPU cannot say.
std::optional<bool> upperVectorStateInUse() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid_count(0xD, 1, &a, &b, &c, &d) || !(a & 4)) return std::nullopt;
  uint32_t lo = 0, hi = 0;
  asm volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(1));
  return (lo & 4) != 0;
}
#endif

// The encoder's AVX routines leave the upper vector state in use, which slows the SSE code of
// whatever runs next on the thread (Bullet's); writePng must clear it before it returns.
TEST(Png, LeavesTheUpperVectorStateClear) {
#if defined(__x86_64__)
  if (!upperVectorStateInUse()) GTEST_SKIP() << "the CPU does not report XINUSE";
  Image img;
  img.width = img.height = 64;
  img.rgb.assign(3u * 64 * 64, 0);
  for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = static_cast<uint8_t>(i * 7 / 5);
  writePng(::testing::TempDir() + "/render_png_upper.png", img);
  EXPECT_FALSE(*upperVectorStateInUse());
#else
  GTEST_SKIP() << "x86-64 only";
#endif
}

// The file's chunks, each CRC checked, and its IDAT data inflated by zlib (which checks the
// Adler-32): the bytes a PNG decoder sees, without libpng's leniency.
std::vector<uint8_t> inflatedRows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> file((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  std::vector<uint8_t> idat;
  auto be32 = [&](size_t i) {
    return uint32_t(file[i]) << 24 | uint32_t(file[i + 1]) << 16 | uint32_t(file[i + 2]) << 8 |
           file[i + 3];
  };
  for (size_t i = 8; i + 12 <= file.size();) {
    const uint32_t n = be32(i);
    const uint8_t* type = file.data() + i + 4;
    EXPECT_EQ(crc32(crc32(0, nullptr, 0), type, 4 + n), be32(i + 8 + n))
        << "CRC of chunk " << std::string(type, type + 4);
    if (std::string(type, type + 4) == "IDAT") idat.insert(idat.end(), type + 4, type + 4 + n);
    i += 12 + n;
  }
  std::vector<uint8_t> rows(64u << 20);
  uLongf size = rows.size();
  EXPECT_EQ(uncompress(rows.data(), &size, idat.data(), idat.size()), Z_OK);
  rows.resize(size);
  return rows;
}

// A writer keeps the compressed bands whose rows did not change, yet the file is byte for byte
// what a fresh writer makes of the same image.
TEST(Png, KeptBandsGiveTheSameFileAsAFreshWriter) {
  const std::string dir = ::testing::TempDir();
  constexpr int kRows = PngWriter::kBandRows;
  Image a;
  a.width = 70;
  a.height = 4 * kRows + 9;  // a short last band
  a.rgb.resize(3u * a.width * a.height);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c)
        a.rgb[3 * (size_t(y) * a.width + x) + c] = static_cast<uint8_t>(x * (c + 1) + y * y / 7);
  PngWriter kept;
  kept.write(dir + "/png_kept_a.png", a);
  EXPECT_EQ(kept.bands(), 5);
  EXPECT_EQ(kept.bandsCompressed(), 5);
  kept.write(dir + "/png_kept_a2.png", a);
  EXPECT_EQ(kept.bandsCompressed(), 0);
  // one pixel in the middle of band 1; the last row of band 2, which band 3's first row is
  // filtered against
  Image b = a;
  b.rgb[3 * (size_t(kRows + kRows / 2) * b.width + 5)] ^= 0xff;
  b.rgb[3 * (size_t(3 * kRows - 1) * b.width + 9) + 1] ^= 0x55;
  kept.write(dir + "/png_kept_b.png", b);
  EXPECT_EQ(kept.bandsCompressed(), 3);
  PngWriter fresh;
  fresh.write(dir + "/png_fresh_b.png", b);
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(dir + "/png_kept_b.png"), bytes(dir + "/png_fresh_b.png"));
  EXPECT_EQ(bytes(dir + "/png_kept_a.png"), bytes(dir + "/png_kept_a2.png"));
  EXPECT_EQ(readPng(dir + "/png_kept_b.png").rgb, b.rgb);
  // zlib agrees: the rows inflate, each behind its "up" filter byte
  const std::vector<uint8_t> rows = inflatedRows(dir + "/png_kept_b.png");
  ASSERT_EQ(rows.size(), (3u * b.width + 1) * b.height);
  for (int y = 0; y < b.height; ++y) EXPECT_EQ(rows[(3u * b.width + 1) * y], 2) << "row " << y;
  // back to a: the writer compares against b now (a stale copy of a would keep b's bands)
  kept.write(dir + "/png_kept_a3.png", a);
  EXPECT_EQ(kept.bandsCompressed(), 3);
  EXPECT_EQ(bytes(dir + "/png_kept_a3.png"), bytes(dir + "/png_kept_a.png"));
  // a different size starts over
  Image c = b;
  c.height -= 1;
  c.rgb.resize(3u * c.width * c.height);
  kept.write(dir + "/png_kept_c.png", c);
  EXPECT_EQ(kept.bandsCompressed(), 5);
  EXPECT_EQ(readPng(dir + "/png_kept_c.png").rgb, c.rgb);
}

// noise does not deflate: the compressed rows outgrow the first output buffer, which must grow
TEST(Png, IncompressibleImageRoundTrips) {
  const std::string path = ::testing::TempDir() + "/render_png_noise.png";
  Image img;
  img.width = 301;  // odd, so rows are not a multiple of any SIMD width
  img.height = 77;
  img.rgb.resize(3u * img.width * img.height);
  uint32_t x = 12345;
  for (uint8_t& v : img.rgb) {
    x = x * 1664525u + 1013904223u;  // LCG: a fixed sequence, no RNG state
    v = static_cast<uint8_t>(x >> 24);
  }
  writePng(path, img);
  const Image back = readPng(path);
  EXPECT_EQ(back.width, img.width);
  EXPECT_EQ(back.height, img.height);
  EXPECT_EQ(back.rgb, img.rgb);
  EXPECT_GT(fs::file_size(path), img.rgb.size()) << "noise should not compress";
  EXPECT_EQ(inflatedRows(path).size(), (3u * img.width + 1) * img.height);
}

// the read-back's RGBA -> RGB: every pixel count around the 16-pixel SIMD step, at an odd offset
TEST(Image, DropAlphaKeepsEachPixelsColourInOrder) {
  std::vector<uint8_t> rgba(4 * 70 + 1);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<uint8_t>(i * 37 + 11);
  for (size_t n : {0, 1, 15, 16, 17, 31, 32, 33, 70}) {
    const uint8_t* in = rgba.data() + 1;  // unaligned
    std::vector<uint8_t> rgb(3 * n + 1, 0xee);
    dropAlpha(in, n, rgb.data());
    for (size_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(rgb[3 * p + c], in[4 * p + c]) << n << " px, " << p;
    EXPECT_EQ(rgb[3 * n], 0xee) << "wrote past " << n << " pixels";
  }
}

// a terrain under the frames, so their base layer (drawn once, copied under each frame) matters
HeightRaster slopeRaster() {
  HeightRaster r;
  r.nx = r.ny = 41;
  r.dx = r.dy = 0.5;
  r.origin = {-10, -10};
  for (int iy = 0; iy < r.ny; ++iy)
    for (int ix = 0; ix < r.nx; ++ix) r.z.push_back(0.1f * ix + 0.05f * iy);
  return r;
}

// Overlays and the explored mask that reach past the map stop at its edge: the margins, the legend
// and the header are the same pixels with or without them, in frames (drawn in parts over a cached
// base) and in a multisampled picture (drawn whole).
TEST(Renderer, OverlaysAndMaskStopAtTheMapsEdge) {
  Scene plain;
  plain.terrain = slopeRaster();  // the view is its extent, -10..10 m
  plain.header.scenario = "edge";
  plain.header.time_s = 1.5;
  Scene spilled = plain;
  // a bubble on the map's top-right corner (over the header and the legend) and a mask wider
  // than the map
  spilled.overlays.discs.push_back({{10, 10, 0}, 4.0, kRed, true, "hazards"});
  spilled.overlays.polylines.push_back({{{-14, -5, 0}, {14, -5, 0}}, kGreen, 12.0f, false, "path"});
  spilled.explored.nx = spilled.explored.ny = 4;
  spilled.explored.dx = spilled.explored.dy = 8;
  spilled.explored.origin = {-16, -16};
  spilled.explored.value.assign(16, 0);
  for (int samples : {0, 4}) {
    RenderOptions o = options();
    o.msaa_samples = samples;
    const Image a = renderer().render(plain, o), b = renderer().render(spilled, o);
    const Layout L = Layout::compute(plain, o.width, o.height);
    int inside_changed = 0, outside_changed = 0;
    for (int y = 0; y < o.height; ++y)
      for (int x = 0; x < o.width; ++x) {
        const bool changed = a.pixel(x, y) != b.pixel(x, y);
        // a pixel's width of slack at the map's (fractional) edge
        const bool outside = x + 1 < L.map_px[0] || x > L.map_px[2] + 1 || y + 1 < L.map_px[1] ||
                             y > L.map_px[3] + 1;
        const bool inside = x > L.map_px[0] + 1 && x + 1 < L.map_px[2] && y > L.map_px[1] + 1 &&
                            y + 1 < L.map_px[3];
        outside_changed += outside && changed;
        inside_changed += inside && changed;
      }
    EXPECT_EQ(outside_changed, 0) << samples << " samples";
    EXPECT_GT(inside_changed, 1000) << samples << " samples";
  }
}

// Frames keep the explored layer between calls and mend only the tiles whose cells became
// explored: every frame must equal the same scene drawn whole.
TEST(Renderer, MendedExploredLayerEqualsOneDrawnWhole) {
  Scene s;
  s.terrain = slopeRaster();
  MaskRaster mask;
  mask.nx = 37;  // cells that straddle the 32 px tiles at odd places
  mask.ny = 29;
  mask.dx = mask.dy = 0.45;
  mask.origin = {-9.3, -7.1};
  // frame k: cells within a growing radius of a moving point; frame 4 forgets one cell
  auto maskAt = [&](int k) {
    MaskRaster m = mask;
    m.value.assign(static_cast<size_t>(m.nx) * m.ny, 0);
    for (int j = 0; j <= k; ++j)
      for (int iy = 0; iy < m.ny; ++iy)
        for (int ix = 0; ix < m.nx; ++ix) {
          const double x = m.origin.x() + (ix + 0.5) * m.dx, y = m.origin.y() + (iy + 0.5) * m.dy;
          if (std::hypot(x - (-6.0 + 3 * j), y - (-4.0 + 2 * j)) < 1.0 + 0.7 * j)
            m.value[static_cast<size_t>(iy) * m.nx + ix] = 1;
        }
    if (k == 4) m.value[static_cast<size_t>(10) * m.nx + 12] = 0;
    return m;
  };
  const RenderOptions o = options();
  constexpr int kFrames = 6;
  std::vector<Image> mended;
  for (int k = 0; k < kFrames; ++k) {
    s.explored = maskAt(k);
    mended.push_back(renderer().render(s, o));
  }
  for (int k = 0; k < kFrames; ++k) {
    // another placement first, so the layer is drawn whole
    s.explored = maskAt(k);
    s.explored.nx -= 1;
    s.explored.value.resize(static_cast<size_t>(s.explored.nx) * s.explored.ny);
    renderer().render(s, o);
    s.explored = maskAt(k);
    EXPECT_EQ(mended[k].rgb, renderer().render(s, o).rgb) << "frame " << k;
  }
  // the mask is drawn: a cell explored only from frame 1 on is darker in frame 0
  const Layout L = Layout::compute(s, kSize, kSize);
  const auto before = at(mended[0], L, -3.0, -2.0), after = at(mended[1], L, -3.0, -2.0);
  EXPECT_LT(int(before[0]) + before[1] + before[2], int(after[0]) + after[1] + after[2] - 60);
}

// RenderOptions::frame_cache picks the cached path by name; its pictures equal whole ones drawn
// without multisampling, frame after frame, and with multisampling it is not used.
TEST(Renderer, FrameCacheDrawsWhatAWholePictureDraws) {
  Scene s;
  s.terrain = slopeRaster();
  s.obstacles.push_back({{-6, 6}, 1.0});
  s.header.scenario = "cache";
  s.explored.nx = s.explored.ny = 10;
  s.explored.dx = s.explored.dy = 2;
  s.explored.origin = {-10, -10};
  s.explored.value.assign(100, 0);
  RenderOptions cached = options(), whole = options();
  whole.frame_cache = false;
  for (int k = 0; k < 4; ++k) {
    s.header.time_s = 0.5 * k;
    s.trajectory.push_back({0.5 * k, {-8.0 + 3 * k, -6.0 + k, 0.5 * k}});
    s.vehicle = Footprint{{-8.0 + 3 * k, -6.0 + k}, 0.3 * k, 1.0, 0.6};
    s.overlays.discs.push_back({{-5.0 + 3 * k, 2, 0}, 1.5, kRed, true, "hazards"});
    for (int i = 0; i < 10 * (k + 1); ++i) s.explored.value[i] = 1;
    const Image a = renderer().render(s, cached), b = renderer().render(s, whole);
    EXPECT_EQ(a.rgb, b.rgb) << "frame " << k;
  }
  // multisampled: drawn whole whether asked for or not
  cached.msaa_samples = whole.msaa_samples = 4;
  EXPECT_EQ(renderer().render(s, cached).rgb, renderer().render(s, whole).rgb);
}

TEST(Output, FramesShowEachStateOverTheBaseAndMakeAVideo) {
  const std::string dir = ::testing::TempDir() + "/render_frames_test";
  fs::remove_all(dir);
  fs::create_directories(dir + "/frames");
  { std::ofstream(dir + "/frames/000009.png") << "a frame of an earlier run"; }
  Scene base;
  base.terrain = slopeRaster();
  base.obstacles.push_back({{-6, 6}, 1.0});
  base.header.scenario = "frames";
  RenderOptions o = options();
  o.width = o.height = 64;
  // frame i: a hazard bubble at x = -5 + 5 i and the vehicle beside it
  auto state = [](int i) {
    FrameState f;
    f.t = 0.5 * i;
    f.trajectory = {{0, {-8, -8, 0}}, {f.t, {-8.0 + i, -6, 0}}};
    f.vehicle = Footprint{{-8.0 + i, -6}, 0.0, 1.0, 0.6};
    f.overlays.discs.push_back({{-5.0 + 5 * i, 0, 0}, 1.5, kRed, true, "hazards"});
    return f;
  };
  {
    FrameRenderer frames(dir + "/frames", base, o);
    for (int i = 0; i < 3; ++i) frames.add(state(i));
    frames.finish();
    EXPECT_EQ(frames.count(), 3);
  }
  EXPECT_FALSE(fs::exists(dir + "/frames/000009.png")) << "an old frame was left";
  EXPECT_FALSE(fs::exists(dir + "/frames/000003.png"));
  // each frame is exactly the full picture of base + its state: nothing of an earlier frame
  // stays in the reused base layer
  for (int i = 0; i < 3; ++i) {
    Scene full = base;
    FrameState f = state(i);
    full.trajectory = f.trajectory;
    full.vehicle = f.vehicle;
    full.overlays = f.overlays;
    full.header.time_s = f.t;
    char name[32];
    std::snprintf(name, sizeof name, "/frames/%06d.png", i);
    const Image got = readPng(dir + name);
    ASSERT_EQ(got.width, 64);
    EXPECT_EQ(got.rgb, renderer().render(full, o).rgb) << "frame " << i;
  }
  const Layout L = Layout::compute(base, 64, 64);
  EXPECT_TRUE(near(at(readPng(dir + "/frames/000002.png"), L, 5.9, 0), rgb(kRed)));
  EXPECT_FALSE(near(at(readPng(dir + "/frames/000000.png"), L, 5.9, 0), rgb(kRed)));
  const VideoResult v = encodeVideo(dir + "/frames", dir + "/video.mp4", 5);
  if (findProgram("ffmpeg").empty()) {
    EXPECT_FALSE(v.ok);
    EXPECT_NE(v.message.find("ffmpeg"), std::string::npos);
  } else {
    EXPECT_TRUE(v.ok) << v.message;
    EXPECT_GT(fs::file_size(dir + "/video.mp4"), 0u);
  }
}

}  // namespace
}  // namespace hapsim::render
