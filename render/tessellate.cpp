#include "render/tessellate.h"

namespace hapsim::render {

using Vec2 = Batch::Vec2;

void Batch::use(Mode mode, uint32_t texture) {
  if (cmds_.empty() || cmds_.back().mode != mode || cmds_.back().texture != texture)
    cmds_.push_back({mode, texture, verts_.size(), 0});
}

void Batch::vertex(const Vec2& p, const Color& c, float u, float v, float r_out, float r_in) {
  verts_.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), c.r, c.g, c.b, c.a, u, v,
                    r_out, r_in});
  cmds_.back().count++;
}

void Batch::triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Color& ca, const Color& cb,
                     const Color& cc) {
  use(Mode::kColor, 0);
  vertex(a, ca);
  vertex(b, cb);
  vertex(c, cc);
}

void Batch::segment(const Vec2& a, const Vec2& b, double width, const Color& ca, const Color& cb) {
  const Vec2 d = b - a;
  const double len = d.norm();
  if (len < 1e-9) return;
  const Vec2 n = Vec2(-d.y(), d.x()) / len * (0.5 * width);
  triangle(a + n, a - n, b - n, ca, ca, cb);
  triangle(a + n, b - n, b + n, ca, cb, cb);
}

void Batch::ring(const Vec2& c, double r, double width, const Color& col) {
  const double ri = r - 0.5 * width;
  circle(c, r + 0.5 * width, ri > 0 ? ri : -1.0, col);
}

void Batch::circle(const Vec2& c, double r_out, double r_in, const Color& col) {
  use(Mode::kCircle, 0);
  const double h = r_out + 1.0;  // room for the coverage ramp
  const auto ro = static_cast<float>(r_out), ri = static_cast<float>(r_in);
  const Vec2 corner[4] = {c + Vec2(-h, -h), c + Vec2(h, -h), c + Vec2(h, h), c + Vec2(-h, h)};
  for (int k : {0, 1, 2, 0, 2, 3}) {
    const Vec2 d = corner[k] - c;
    vertex(corner[k], col, static_cast<float>(d.x()), static_cast<float>(d.y()), ro, ri);
  }
}

void Batch::polyline(const std::vector<Vec2>& pts, const std::vector<Color>& cols, double width,
                     bool closed) {
  // points closer than a fraction of a pixel add triangles but nothing visible
  std::vector<Vec2> p;
  std::vector<Color> c;
  for (size_t i = 0; i < pts.size(); ++i)
    if (p.empty() || (pts[i] - p.back()).norm() >= kMinPointSpacingPx || i + 1 == pts.size()) {
      if (!p.empty() && (pts[i] - p.back()).norm() < kMinPointSpacingPx) p.pop_back(), c.pop_back();
      p.push_back(pts[i]);
      c.push_back(cols[i]);
    }
  if (closed && p.size() > 2 && (p.front() - p.back()).norm() < kMinPointSpacingPx)
    p.pop_back(), c.pop_back();
  if (p.size() < 2) return;
  if (closed) p.push_back(p[0]), c.push_back(c[0]);
  const size_t segs = p.size() - 1;
  std::vector<Vec2> normal(segs);
  for (size_t i = 0; i < segs; ++i) {
    const Vec2 d = p[i + 1] - p[i];
    const double len = d.norm();
    normal[i] = len > 1e-12 ? Vec2(-d.y(), d.x()) / len : Vec2(0, 0);
  }
  const double h = 0.5 * width;
  std::vector<bool> sharp(p.size(), false);
  // offset of the segment's edge at vertex v, given the segment's own normal
  auto offset = [&](size_t v, size_t seg) -> Vec2 {
    const bool has_prev = v > 0 || closed, has_next = v < segs || closed;
    if (!has_prev || !has_next) return normal[seg] * h;
    const Vec2& a = normal[v > 0 ? v - 1 : segs - 1];
    const Vec2& b = normal[v < segs ? v : 0];
    const Vec2 m = a + b;
    const double mn = m.norm();
    const double cos_half = mn > 1e-12 ? (m / mn).dot(a) : 0.0;
    if (cos_half < kMiterMinCos) {
      sharp[v] = true;
      return normal[seg] * h;
    }
    return m / mn * (h / cos_half);
  };
  for (size_t i = 0; i < segs; ++i) {
    const Vec2 oa = offset(i, i), ob = offset(i + 1, i);
    triangle(p[i] + oa, p[i] - oa, p[i + 1] - ob, c[i], c[i], c[i + 1]);
    triangle(p[i] + oa, p[i + 1] - ob, p[i + 1] + ob, c[i], c[i + 1], c[i + 1]);
  }
  if (width >= kRoundJoinMinPx)
    for (size_t v = 0; v < p.size(); ++v)
      if (sharp[v]) disc(p[v], h, c[v]);
}

void Batch::rect(const Vec2& lo, const Vec2& hi, const Color& c) {
  triangle(lo, {hi.x(), lo.y()}, hi, c);
  triangle(lo, hi, {lo.x(), hi.y()}, c);
}

void Batch::texturedRect(Mode mode, uint32_t tex, const Vec2& lo, const Vec2& hi, const Vec2& uv_lo,
                         const Vec2& uv_hi, const Color& c) {
  use(mode, tex);
  const float u0 = static_cast<float>(uv_lo.x()), v0 = static_cast<float>(uv_lo.y());
  const float u1 = static_cast<float>(uv_hi.x()), v1 = static_cast<float>(uv_hi.y());
  vertex(lo, c, u0, v0);
  vertex({hi.x(), lo.y()}, c, u1, v0);
  vertex(hi, c, u1, v1);
  vertex(lo, c, u0, v0);
  vertex(hi, c, u1, v1);
  vertex({lo.x(), hi.y()}, c, u0, v1);
}

}  // namespace hapsim::render
