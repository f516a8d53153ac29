#pragma once
// render::Batch: a picture's shapes tessellated on the CPU into triangles in picture pixels
// (x right, y down), grouped into draw commands by shading mode and texture. No GL here: the GL
// backend uploads the vertices as they are, and tests check the geometry directly.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/colormap.h"

namespace hapsim::render {

/// One vertex as the shaders take it.
struct Vertex {
  float x, y;                 ///< picture px
  float r, g, b, a;           ///< colour
  float u, v;                 ///< texture coordinates; kCircle: the offset from the centre (px)
  float r_out = 0, r_in = 0;  ///< kCircle: the radii (px)
};

/// How a command's fragments are shaded. kCircle: a disc or ring on one quad, the fragment
/// shader keeping the pixels between the radii (a polygon disc costs llvmpipe a dozen or more
/// triangles, and a frame holds hundreds of discs).
enum class Mode : int { kColor = 0, kTextureRgba = 1, kTextureAlpha = 2, kCircle = 3 };
constexpr int kModes = 4;

/// A run of `count` vertices from `first`, drawn as triangles in one mode with one texture (a GL
/// texture name; 0: none).
struct Command {
  Mode mode;
  uint32_t texture;
  size_t first, count;
};

/// Below this width (px) a polyline's sharp joins get no round cap.
constexpr double kRoundJoinMinPx = 2.5;
/// Polyline points closer than this (px) are merged.
constexpr double kMinPointSpacingPx = 0.75;
/// A polyline join whose half-angle cosine is below this (a turn sharper than 120 degrees) is
/// round, not mitred; so a mitre reaches at most width / 2 / kMiterMinCos from its point.
constexpr double kMiterMinCos = 0.5;

class Batch {
 public:
  using Vec2 = Eigen::Vector2d;

  /// Starts a new command unless the last one has the same mode and texture.
  void use(Mode mode, uint32_t texture);
  /// Appends a vertex to the last command (call use() first).
  void vertex(const Vec2& p, const Color& c, float u = 0, float v = 0, float r_out = 0,
              float r_in = 0);
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Color& ca, const Color& cb,
                const Color& cc);
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Color& col) {
    triangle(a, b, c, col, col, col);
  }
  /// A segment as a quad `width` px wide, colour blending from ca to cb.
  void segment(const Vec2& a, const Vec2& b, double width, const Color& ca, const Color& cb);
  void segment(const Vec2& a, const Vec2& b, double width, const Color& c) {
    segment(a, b, width, c, c);
  }
  void disc(const Vec2& c, double r, const Color& col) { circle(c, r, -1.0, col); }
  /// A ring of radius r, `width` px wide.
  void ring(const Vec2& c, double r, double width, const Color& col);
  /// The pixels between radii r_in and r_out of c (r_in < 0: the whole disc), on one quad with
  /// a pixel of room around r_out for the coverage ramp.
  void circle(const Vec2& c, double r_out, double r_in, const Color& col);
  /// Polyline with per-point colours: one quad per segment, mitred at the joins so neighbouring
  /// quads share edges (no overlap, so translucent lines stay even); sharp turns get round joins.
  void polyline(const std::vector<Vec2>& pts, const std::vector<Color>& cols, double width,
                bool closed);
  void rect(const Vec2& lo, const Vec2& hi, const Color& c);
  /// A textured axis-aligned quad: picture corners lo/hi with texture coordinates uv_lo/uv_hi.
  void texturedRect(Mode mode, uint32_t tex, const Vec2& lo, const Vec2& hi, const Vec2& uv_lo,
                    const Vec2& uv_hi, const Color& c);

  const std::vector<Vertex>& vertices() const { return verts_; }
  const std::vector<Command>& commands() const { return cmds_; }
  void clear() {
    verts_.clear();
    cmds_.clear();
  }

 private:
  std::vector<Vertex> verts_;
  std::vector<Command> cmds_;
};

}  // namespace hapsim::render
