#include "render/chrome.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "render/style.h"

namespace hapsim::render {
namespace {

using Vec2 = Eigen::Vector2d;
using style::kBackground;
using style::kInk;
using style::kWhite;

constexpr int kMinFontPx = 8;
constexpr Color kHeaderBand{0.14f, 0.16f, 0.19f, 1.0f};
constexpr Color kHeaderText{1.0f, 1.0f, 1.0f, 1.0f};
constexpr Color kHeaderDim{0.75f, 0.78f, 0.82f, 1.0f};
constexpr Color kOutcomeGood{0.45f, 0.90f, 0.45f, 1.0f};
constexpr Color kOutcomeBad{1.0f, 0.45f, 0.40f, 1.0f};
constexpr Color kShadow{0.0f, 0.0f, 0.0f, 0.7f};
constexpr Color kScaleBox{1.0f, 1.0f, 1.0f, 0.75f};

// the legend's and the scale bar's text
double labelFontPx(const Layout& L) { return std::max(double(kMinFontPx), 0.8 * L.unit); }
double headerFontPx(const Layout& L) { return std::max(double(kMinFontPx), 1.05 * L.unit); }
Vec2 headerPen(const Layout& L) {
  return Vec2(0.6 * L.unit, 0.5 * L.header_h + 0.35 * headerFontPx(L));
}

}  // namespace

double niceStep(double range, int count) {
  const double raw = range / std::max(count, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

std::string formatNumber(double v, double step) {
  char b[32];
  const int decimals =
      step >= 1 ? 0 : std::min(3, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(b, sizeof b, "%.*f", decimals, std::abs(v) < 1e-9 ? 0.0 : v);
  return b;
}

const GlyphAtlas* TextPainter::atlas(double size_px, uint32_t& texture) {
  return textures_.glyphs(std::max(kMinFontPx, static_cast<int>(std::lround(size_px))), texture);
}

double TextPainter::draw(const std::string& s, Vec2 pen, double size_px, const Color& c,
                         bool shadow) {
  uint32_t tex = 0;
  const GlyphAtlas* a = atlas(size_px, tex);
  if (!a) return 0;
  if (shadow) draw(s, pen + Vec2(1, 1), size_px, kShadow);
  pen = Vec2(std::round(pen.x()), std::round(pen.y()));
  const double x0 = pen.x();
  for (char ch : s) {
    const Glyph& g = a->glyph(ch);
    if (g.w > 0 && g.h > 0) {
      const Vec2 lo(pen.x() + g.left, pen.y() - g.top);
      const Vec2 hi = lo + Vec2(g.w, g.h);
      batch_.texturedRect(Mode::kTextureAlpha, tex, lo, hi,
                          Vec2(double(g.x) / a->width, double(g.y) / a->height),
                          Vec2(double(g.x + g.w) / a->width, double(g.y + g.h) / a->height), c);
    }
    pen.x() += g.advance;
  }
  return pen.x() - x0;
}

double TextPainter::width(const std::string& s, double size_px) {
  uint32_t tex = 0;
  const GlyphAtlas* a = atlas(size_px, tex);
  return a ? a->textWidth(s) : 0;
}

void fixedChrome(Batch& b, TextPainter& text, const Scene& s, const Layout& L,
                 const LayerSet& layers) {
  {
    const double W = L.width, H = L.height;
    const std::array<int, 4> c = mapClip(L);
    const double x0 = c[0], y0 = c[1], x1 = c[2], y1 = c[3];
    b.rect({0, 0}, {W, y0}, kBackground);
    b.rect({0, y1}, {W, H}, kBackground);
    b.rect({0, y0}, {x0, y1}, kBackground);
    b.rect({x1, y0}, {W, y1}, kBackground);
  }

  // legend panel: two colour bars side by side (ground, path) with shared ticks
  const double u = L.unit, small = labelFontPx(L);
  if (layers.has("legend")) {
    const double x0 = L.width - L.legend_w + 0.6 * u, top = L.header_h + 2.2 * u;
    const double bar_w = 0.8 * u, bar_h = std::max(4 * u, 0.4 * (L.height - L.header_h));
    text.draw("z (m)", {x0, top - 0.8 * u}, small, kInk);
    const int kSteps = 64;
    for (int i = 0; i < kSteps; ++i) {
      const double t0 = double(i) / kSteps, t1 = double(i + 1) / kSteps;
      // top of the bar is the highest elevation
      const double y0 = top + (1 - t1) * bar_h, y1 = top + (1 - t0) * bar_h;
      const double tm = 0.5 * (t0 + t1);
      b.rect({x0, y0}, {x0 + bar_w, y1}, terrainColor(tm));
      b.rect({x0 + bar_w, y0}, {x0 + 2 * bar_w, y1}, trajectoryColor(tm));
    }
    b.polyline({{x0, top}, {x0 + 2 * bar_w, top}, {x0 + 2 * bar_w, top + bar_h}, {x0, top + bar_h}},
               std::vector<Color>(4, kInk), 1.0, true);
    const double span = L.z_range.y() - L.z_range.x();
    const double step = niceStep(span, 5);
    for (double z = std::ceil(L.z_range.x() / step) * step; z <= L.z_range.y() + 1e-9; z += step) {
      const double y = top + (1 - (z - L.z_range.x()) / span) * bar_h;
      b.segment({x0 + 2 * bar_w, y}, {x0 + 2 * bar_w + 0.3 * u, y}, 1.0, kInk);
      text.draw(formatNumber(z, step), {x0 + 2 * bar_w + 0.45 * u, y + 0.3 * small}, small, kInk);
    }
    // which bar is which: a bare "ground / path" under the pair read as a caption of both
    text.draw("left: ground", {x0, top + bar_h + 1.2 * u}, small * 0.85, kInk);
    text.draw("right: path", {x0, top + bar_h + 2.2 * u}, small * 0.85, kInk);
  }

  if (layers.has("header")) {
    b.rect({0, 0}, {double(L.width), L.header_h}, kHeaderBand);
    if (!s.header.scenario.empty())
      text.draw(s.header.scenario, headerPen(L), headerFontPx(L), kHeaderText);
  }
}

void scaleBar(Batch& b, TextPainter& text, const Layout& L, const LayerSet& layers) {
  if (!layers.has("legend")) return;
  const double u = L.unit, small = labelFontPx(L);
  const double map_w_m = (L.map_px[2] - L.map_px[0]) / L.px_per_m;
  const double len_m = niceStep(map_w_m / 5, 1);
  const double len_px = len_m * L.px_per_m;
  const Vec2 o(L.map_px[0] + u, L.map_px[3] - u);
  const std::string label = formatNumber(len_m, len_m) + " m";
  const double box_w = std::max(len_px, text.width(label, small)) + u;
  b.rect(o + Vec2(-0.5 * u, -1.9 * u), o + Vec2(box_w - 0.5 * u, 0.5 * u), kScaleBox);
  b.rect(o + Vec2(0, -0.35 * u), o + Vec2(0.5 * len_px, 0), kInk);
  b.rect(o + Vec2(0.5 * len_px, -0.35 * u), o + Vec2(len_px, 0), kWhite);
  b.polyline({o + Vec2(0, -0.35 * u), o + Vec2(len_px, -0.35 * u), o + Vec2(len_px, 0), o},
             std::vector<Color>(4, kInk), 1.0, true);
  text.draw(label, o + Vec2(0, -0.6 * u), small, kInk);
}

void headerText(TextPainter& text, const Scene& s, const Layout& L, const LayerSet& layers) {
  if (!layers.has("header")) return;
  const double big = headerFontPx(L), u = L.unit;
  Vec2 pen = headerPen(L);
  const Header& h = s.header;
  auto part = [&](const std::string& str, const Color& c, bool draw) {
    if (str.empty()) return;
    pen.x() += (draw ? text.draw(str, pen, big, c) : text.width(str, big)) + 1.2 * u;
  };
  part(h.scenario, kHeaderText, false);  // drawn with the fixed chrome
  if (h.time_s >= 0) {
    char t[48];
    std::snprintf(t, sizeof t, "t = %.1f s", h.time_s);
    part(t, kHeaderDim, true);
  }
  if (h.outcome)
    part(toString(*h.outcome), *h.outcome == Outcome::reached ? kOutcomeGood : kOutcomeBad, true);
  part(h.extra, kHeaderDim, true);
}

}  // namespace hapsim::render
