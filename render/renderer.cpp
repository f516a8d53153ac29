#include "render/renderer.h"

#include <EGL/egl.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <stdexcept>

#include "core/hash.h"
#include "core/units.h"
#include "render/colormap.h"
#include "render/egl_context.h"
#include "render/font.h"
#include "render/layout.h"

namespace hapsim::render {
namespace {

using Vec2 = Eigen::Vector2d;

constexpr int kMinFontPx = 8;

// --- hillshade: light from the north-west, 45 degrees up ---
constexpr double kLightAzimuthDeg = 315, kLightAltitudeDeg = 45;
constexpr double kShadeZFactor = 3.0;   // exaggerates relief so gentle hills read
constexpr double kShadeAmbient = 0.35;  // flat ground keeps its colour; slopes go 0.35..1.25
constexpr double kShadeMax = 1.25;

// --- colours ---
constexpr Color kBackground{0.93f, 0.93f, 0.92f, 1.0f};
constexpr Color kHeaderBand{0.14f, 0.16f, 0.19f, 1.0f};
constexpr Color kHeaderText{1.0f, 1.0f, 1.0f, 1.0f};
constexpr Color kHeaderDim{0.75f, 0.78f, 0.82f, 1.0f};
constexpr Color kOutcomeGood{0.45f, 0.90f, 0.45f, 1.0f};
constexpr Color kOutcomeBad{1.0f, 0.45f, 0.40f, 1.0f};
constexpr Color kInk{0.08f, 0.08f, 0.08f, 1.0f};
constexpr Color kShadow{0.0f, 0.0f, 0.0f, 0.7f};
constexpr Color kWhite{1.0f, 1.0f, 1.0f, 1.0f};
constexpr Color kUnknown{0.0f, 0.0f, 0.0f, 0.5f};
constexpr Color kObstacleFill{0.10f, 0.28f, 0.12f, 0.9f};
constexpr Color kObstacleEdge{0.02f, 0.10f, 0.03f, 1.0f};
constexpr Color kSaturatedNode{0.55f, 0.0f, 0.0f, 1.0f};
constexpr Color kTrajectoryUnder{0.0f, 0.0f, 0.0f, 0.55f};
constexpr Color kVehicleFill{1.0f, 1.0f, 1.0f, 0.85f};
constexpr Color kGoalFill{1.0f, 0.84f, 0.0f, 1.0f};
constexpr Color kScaleBox{1.0f, 1.0f, 1.0f, 0.75f};

// --- marker sizes (px at 1024) ---
constexpr double kTrajectoryWidth = 3.5, kOutlineWidth = 1.5, kRingWidth = 2.0;
constexpr double kGoalRadius = 13, kGoalInner = 0.42, kStartRadius = 6;
constexpr double kSaturatedNodePx = 5;
constexpr double kMinDotRadius = 1.5;  // px: smaller dots can fall between pixel centres
constexpr double kTextOffset = 5;
constexpr double kRoundJoinMinPx = 2.5;      // thinner lines need no round joins
constexpr double kMinPointSpacingPx = 0.75;  // polyline points closer than this are merged
constexpr double kMiterMinCos = 0.5;         // joins sharper than 120 degrees are round, not mitred

Color withAlpha(Color c, float a) {
  c.a = a;
  return c;
}

// 1, 2, 2.5 or 5 times a power of ten, near range / count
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

// --- geometry batches in picture pixels ---

struct Vertex {
  float x, y;
  float r, g, b, a;
  float u, v;
  float r_out = 0, r_in = 0;  // kCircle: the radii (px)
};

// kCircle: a disc or ring drawn on one quad, the fragment shader keeping the pixels between the
// radii (with a pixel of coverage ramp at each edge). A polygon disc costs llvmpipe a dozen or
// more triangles; a frame holds hundreds of discs (hazard bubbles, their rings, vertices).
enum class Mode : GLint { kColor = 0, kTextureRgba = 1, kTextureAlpha = 2, kCircle = 3 };

struct Command {
  Mode mode;
  GLuint texture;
  size_t first, count;
};

class Batch {
 public:
  void use(Mode mode, GLuint texture) {
    if (cmds_.empty() || cmds_.back().mode != mode || cmds_.back().texture != texture)
      cmds_.push_back({mode, texture, verts_.size(), 0});
  }
  void vertex(const Vec2& p, const Color& c, float u = 0, float v = 0, float r_out = 0,
              float r_in = 0) {
    verts_.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), c.r, c.g, c.b, c.a, u,
                      v, r_out, r_in});
    cmds_.back().count++;
  }
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Color& ca, const Color& cb,
                const Color& cc) {
    use(Mode::kColor, 0);
    vertex(a, ca);
    vertex(b, cb);
    vertex(c, cc);
  }
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Color& col) {
    triangle(a, b, c, col, col, col);
  }

  /// A segment as a quad `width` px wide, colour blending from ca to cb.
  void segment(const Vec2& a, const Vec2& b, double width, const Color& ca, const Color& cb) {
    const Vec2 d = b - a;
    const double len = d.norm();
    if (len < 1e-9) return;
    const Vec2 n = Vec2(-d.y(), d.x()) / len * (0.5 * width);
    triangle(a + n, a - n, b - n, ca, ca, cb);
    triangle(a + n, b - n, b + n, ca, cb, cb);
  }
  void segment(const Vec2& a, const Vec2& b, double width, const Color& c) {
    segment(a, b, width, c, c);
  }

  void disc(const Vec2& c, double r, const Color& col) { circle(c, r, -1.0, col); }
  void ring(const Vec2& c, double r, double width, const Color& col) {
    const double ri = r - 0.5 * width;
    circle(c, r + 0.5 * width, ri > 0 ? ri : -1.0, col);
  }
  /// The pixels between radii r_in and r_out of c (r_in < 0: the whole disc), on one quad.
  void circle(const Vec2& c, double r_out, double r_in, const Color& col) {
    use(Mode::kCircle, 0);
    const double h = r_out + 1.0;  // room for the coverage ramp
    const auto ro = static_cast<float>(r_out), ri = static_cast<float>(r_in);
    const Vec2 corner[4] = {c + Vec2(-h, -h), c + Vec2(h, -h), c + Vec2(h, h), c + Vec2(-h, h)};
    for (int k : {0, 1, 2, 0, 2, 3}) {
      const Vec2 d = corner[k] - c;
      vertex(corner[k], col, static_cast<float>(d.x()), static_cast<float>(d.y()), ro, ri);
    }
  }
  /// Polyline with per-point colours: one quad per segment, mitred at the joins so neighbouring
  /// quads share edges (no overlap, so translucent lines stay even); sharp turns get round joins.
  void polyline(const std::vector<Vec2>& pts, const std::vector<Color>& cols, double width,
                bool closed) {
    // points closer than a fraction of a pixel add triangles but nothing visible
    std::vector<Vec2> p;
    std::vector<Color> c;
    for (size_t i = 0; i < pts.size(); ++i)
      if (p.empty() || (pts[i] - p.back()).norm() >= kMinPointSpacingPx || i + 1 == pts.size()) {
        if (!p.empty() && (pts[i] - p.back()).norm() < kMinPointSpacingPx)
          p.pop_back(), c.pop_back();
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
  void rect(const Vec2& lo, const Vec2& hi, const Color& c) {
    triangle(lo, {hi.x(), lo.y()}, hi, c);
    triangle(lo, hi, {lo.x(), hi.y()}, c);
  }
  /// A textured axis-aligned quad: picture corners lo/hi with texture coordinates uv_lo/uv_hi.
  void texturedRect(Mode mode, GLuint tex, const Vec2& lo, const Vec2& hi, const Vec2& uv_lo,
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

// --- GL helpers ---

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec2 a_radii;
uniform vec2 u_size;
out vec4 v_color;
out vec2 v_uv;
out vec2 v_radii;
void main() {
  // picture pixels (y down) to clip space with y down too: the framebuffer holds the picture
  // upside down, so its first row (GL's bottom) is the picture's top and reads back in order
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, a_pos.y / u_size.y * 2.0 - 1.0, 0.0, 1.0);
  v_color = a_color;
  v_uv = a_uv;
  v_radii = a_radii;
}
)";

// one program per mode: llvmpipe runs both sides of a branch, so a shared shader would sample a
// texture for every plain-coloured fragment
constexpr const char* kFragmentHead = R"(#version 330 core
in vec4 v_color;
in vec2 v_uv;
in vec2 v_radii;
uniform sampler2D u_tex;
out vec4 o_color;
)";
constexpr const char* kFragmentBody[] = {
    "void main() { o_color = v_color; }\n",
    "void main() { o_color = texture(u_tex, v_uv) * v_color; }\n",
    "void main() { o_color = vec4(v_color.rgb, v_color.a * texture(u_tex, v_uv).r); }\n",
    // v_uv: the offset from the centre (px); coverage ramps over one pixel at each radius
    "void main() {\n"
    "  float d = length(v_uv);\n"
    "  float a = clamp(v_radii.x - d + 0.5, 0.0, 1.0);\n"
    "  if (v_radii.y >= 0.0) a *= clamp(d - v_radii.y + 0.5, 0.0, 1.0);\n"
    "  if (a <= 0.0) discard;\n"
    "  o_color = vec4(v_color.rgb, v_color.a * a);\n"
    "}\n",
};
constexpr int kModes = 4;

GLuint compile(GLenum kind, const char* src) {
  GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RenderError(std::string("render: shader compile failed: ") + log);
  }
  return s;
}

GLuint makeTexture(int w, int h, GLenum internal, GLenum format, const void* data, GLint filter) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal), w, h, 0, format, GL_UNSIGNED_BYTE,
               data);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

uint8_t toByte(double v) {
  return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
}

// what a run's pictures are drawn in: everything, or for frames four parts, each over the one
// before: what stays the same from frame to frame (background, terrain, obstacles, the margins
// around the map with the legend and the header band), the explored mask (which only grows, so it
// is mended where it changed), the overlays (clipped to the map, see mapClip) and the header's
// time and outcome
enum class Part { kAll, kBase, kExplored, kOverlays, kHeaderTime };

// Side of the square tiles (px) in which a frame's explored layer is mended.
constexpr int kExploredTilePx = 32;

// Hillshaded, elevation-coloured RGBA texels, one per raster sample (alpha 0 where z is NaN).
std::vector<uint8_t> terrainTexels(const HeightRaster& r, const Vec2& z_range) {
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

}  // namespace

// ---------------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------------

struct Renderer::Impl {
  EglContext ctx;
  GLuint program[kModes] = {}, vao = 0, vbo = 0;
  GLint u_size[kModes] = {}, u_tex[kModes] = {};
  // framebuffers: multisampled draw target resolved into a plain one for readback
  GLuint fbo_ms = 0, rb_ms = 0, fbo = 0, rb = 0;
  int fb_w = 0, fb_h = 0, fb_samples = -1;
  // cached textures
  GLuint terrain_tex = 0;
  uint64_t terrain_key = 0;
  GLuint explored_tex = 0;
  uint64_t explored_key = 0;
  int explored_w = 0, explored_h = 0;
  std::vector<uint8_t> explored_texels;
  // the base layer of frames (Part::kBase) drawn once and copied under each frame while its key
  // (terrain, obstacles, layout, layers) stays the same
  GLuint fbo_base = 0, rb_base = 0;
  uint64_t base_key = 0;
  // the base with the explored mask over it (Part::kExplored): drawn for explored_layer_key (the
  // base key and the mask's placement) and the mask explored_drawn, mended tile by tile
  GLuint fbo_explored = 0, rb_explored = 0;
  uint64_t explored_layer_key = 0;
  std::vector<uint8_t> explored_drawn;
  std::vector<uint8_t> readback;  // the picture as RGBA, before dropAlpha
  std::unique_ptr<Font> font;
  std::map<int, GLuint> atlas_tex;
  Batch batch;

  explicit Impl(const std::string& cache_dir) : ctx(cache_dir) {
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    for (int m = 0; m < kModes; ++m) {
      const GLuint fs =
          compile(GL_FRAGMENT_SHADER, (std::string(kFragmentHead) + kFragmentBody[m]).c_str());
      program[m] = glCreateProgram();
      glAttachShader(program[m], vs);
      glAttachShader(program[m], fs);
      glLinkProgram(program[m]);
      glDeleteShader(fs);
      GLint ok = 0;
      glGetProgramiv(program[m], GL_LINK_STATUS, &ok);
      if (!ok) throw RenderError("render: shader link failed");
      u_size[m] = glGetUniformLocation(program[m], "u_size");
      u_tex[m] = glGetUniformLocation(program[m], "u_tex");
    }
    glDeleteShader(vs);
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, x)));
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, r)));
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, u)));
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, r_out)));
    for (GLuint i = 0; i < 4; ++i) glEnableVertexAttribArray(i);
    const std::string font_path = Font::findDefault();
    if (!font_path.empty())
      font = std::make_unique<Font>(font_path);
    else
      std::cerr << "render: no font found (install fonts-dejavu-core or set HAPSIM_FONT); pictures "
                   "have no text\n";
  }

  ~Impl() {
    for (auto& [size, t] : atlas_tex) glDeleteTextures(1, &t);
    if (terrain_tex) glDeleteTextures(1, &terrain_tex);
    if (explored_tex) glDeleteTextures(1, &explored_tex);
    deleteFramebuffers();
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    for (GLuint p : program) glDeleteProgram(p);
  }

  void deleteFramebuffers() {
    if (fbo_ms) glDeleteFramebuffers(1, &fbo_ms), glDeleteRenderbuffers(1, &rb_ms);
    if (fbo) glDeleteFramebuffers(1, &fbo), glDeleteRenderbuffers(1, &rb);
    if (fbo_base) glDeleteFramebuffers(1, &fbo_base), glDeleteRenderbuffers(1, &rb_base);
    if (fbo_explored)
      glDeleteFramebuffers(1, &fbo_explored), glDeleteRenderbuffers(1, &rb_explored);
    fbo_ms = rb_ms = fbo = rb = fbo_base = rb_base = fbo_explored = rb_explored = 0;
    base_key = explored_layer_key = 0;
  }

  void ensureFramebuffer(int w, int h, int samples) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::clamp(samples, 0, static_cast<int>(max_samples));
    if (w == fb_w && h == fb_h && samples == fb_samples) return;
    deleteFramebuffers();
    auto make = [&](GLuint& f, GLuint& r, int s) {
      glGenFramebuffers(1, &f);
      glGenRenderbuffers(1, &r);
      glBindRenderbuffer(GL_RENDERBUFFER, r);
      if (s > 0)
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, w, h);
      else
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      glBindFramebuffer(GL_FRAMEBUFFER, f);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw RenderError("render: framebuffer " + std::to_string(w) + "x" + std::to_string(h) +
                          " incomplete");
    };
    make(fbo, rb, 0);
    if (samples > 0) {
      make(fbo_ms, rb_ms, samples);
    } else {
      make(fbo_base, rb_base, 0);
      make(fbo_explored, rb_explored, 0);
    }
    fb_w = w, fb_h = h, fb_samples = samples;
  }

  static uint64_t terrainKey(const HeightRaster& r, const Vec2& z_range) {
    uint64_t key = fnv1aWords(r.z.data(), r.z.size() * sizeof(float));
    const double meta[] = {double(r.nx), double(r.ny), r.dx, r.dy, z_range.x(), z_range.y()};
    return fnv1aWords(meta, sizeof meta, key);
  }

  GLuint terrainTexture(const HeightRaster& r, const Vec2& z_range, uint64_t key) {
    if (terrain_tex && key == terrain_key) return terrain_tex;
    if (terrain_tex) glDeleteTextures(1, &terrain_tex);
    const std::vector<uint8_t> texels = terrainTexels(r, z_range);
    terrain_tex = makeTexture(r.nx, r.ny, GL_RGBA8, GL_RGBA, texels.data(), GL_LINEAR);
    terrain_key = key;
    return terrain_tex;
  }

  // one byte per cell, 255 where unknown (drawn in Mode::kTextureAlpha in kUnknown): a run's mask
  // changes every frame, so its texture is updated in place while its size stays the same
  GLuint exploredTexture(const MaskRaster& m) {
    const uint64_t key =
        fnv1aWords(m.value.data(), m.value.size(), fnv1aWords(&m.nx, sizeof m.nx) ^ uint64_t(m.ny));
    if (explored_tex && key == explored_key) return explored_tex;
    explored_texels.resize(m.value.size());
    for (size_t i = 0; i < m.value.size(); ++i) explored_texels[i] = m.value[i] == 0 ? 255 : 0;
    if (explored_tex && m.nx == explored_w && m.ny == explored_h) {
      glBindTexture(GL_TEXTURE_2D, explored_tex);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, m.nx, m.ny, GL_RED, GL_UNSIGNED_BYTE,
                      explored_texels.data());
    } else {
      if (explored_tex) glDeleteTextures(1, &explored_tex);
      explored_tex = makeTexture(m.nx, m.ny, GL_R8, GL_RED, explored_texels.data(), GL_NEAREST);
      explored_w = m.nx, explored_h = m.ny;
    }
    explored_key = key;
    return explored_tex;
  }

  const GlyphAtlas* atlas(double size_px, GLuint& tex) {
    if (!font) return nullptr;
    const int px = std::max(kMinFontPx, static_cast<int>(std::lround(size_px)));
    const GlyphAtlas& a = font->atlas(px);
    auto it = atlas_tex.find(px);
    if (it == atlas_tex.end())
      it =
          atlas_tex
              .emplace(px, makeTexture(a.width, a.height, GL_R8, GL_RED, a.alpha.data(), GL_LINEAR))
              .first;
    tex = it->second;
    return &a;
  }

  /// Text with its baseline starting at `pen` (px); returns its width.
  double text(const std::string& s, Vec2 pen, double size_px, const Color& c, bool shadow = false) {
    GLuint tex = 0;
    const GlyphAtlas* a = atlas(size_px, tex);
    if (!a) return 0;
    if (shadow) text(s, pen + Vec2(1, 1), size_px, kShadow);
    pen = Vec2(std::round(pen.x()), std::round(pen.y()));
    const double x0 = pen.x();
    for (char ch : s) {
      const Glyph& g = a->glyph(ch);
      if (g.w > 0 && g.h > 0) {
        const Vec2 lo(pen.x() + g.left, pen.y() - g.top);
        const Vec2 hi = lo + Vec2(g.w, g.h);
        batch.texturedRect(Mode::kTextureAlpha, tex, lo, hi,
                           Vec2(double(g.x) / a->width, double(g.y) / a->height),
                           Vec2(double(g.x + g.w) / a->width, double(g.y + g.h) / a->height), c);
      }
      pen.x() += g.advance;
    }
    return pen.x() - x0;
  }
  double textWidth(const std::string& s, double size_px) {
    GLuint tex = 0;
    const GlyphAtlas* a = atlas(size_px, tex);
    return a ? a->textWidth(s) : 0;
  }

  void draw(int w, int h) {
    const auto& verts = batch.vertices();
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(Vertex)),
                 verts.data(), GL_STREAM_DRAW);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(vao);
    for (int m = 0; m < kModes; ++m) {
      glUseProgram(program[m]);
      glUniform2f(u_size[m], static_cast<float>(w), static_cast<float>(h));
      glUniform1i(u_tex[m], 0);
    }
    for (const Command& c : batch.commands()) {
      if (c.count == 0) continue;
      glUseProgram(program[static_cast<int>(c.mode)]);
      glBindTexture(GL_TEXTURE_2D, c.texture);
      glDrawArrays(GL_TRIANGLES, static_cast<GLint>(c.first), static_cast<GLsizei>(c.count));
    }
  }

  void build(const Scene& s, const Layout& L, const LayerSet& layers, uint64_t terrain_hash,
             Part what);
  void updateExploredLayer(const Scene& s, const Layout& L, const RenderOptions& o,
                           uint64_t terrain_hash);
  // draw() with the scissor on the map area (mapClip)
  void drawInMap(const Layout& L) {
    const std::array<int, 4> c = mapClip(L);
    glEnable(GL_SCISSOR_TEST);
    glScissor(c[0], c[1], std::max(0, c[2] - c[0]), std::max(0, c[3] - c[1]));
    draw(L.width, L.height);
    glDisable(GL_SCISSOR_TEST);
  }
  // the parts build() puts together
  void overlays(const Scene& s, const Layout& L, const LayerSet& layers);
  void fixedChrome(const Scene& s, const Layout& L, const LayerSet& layers);
  void scaleBar(const Layout& L, const LayerSet& layers);
  void headerText(const Scene& s, const Layout& L, const LayerSet& layers);
  static double labelFontPx(const Layout& L);  // the legend's and the scale bar's text
  static double headerFontPx(const Layout& L);
  static Vec2 headerPen(const Layout& L);
};

// Brings fbo_explored to fbo_base with s.explored drawn over it. When only cells that were unknown
// became explored since the last call, only the tiles they touch are drawn again: the base copied
// back into each and the mask drawn over it with the scissor on the tile. A pixel's colour depends
// on its base pixel and its mask texel alone, so the mended layer equals one drawn whole.
void Renderer::Impl::updateExploredLayer(const Scene& s, const Layout& L, const RenderOptions& o,
                                         uint64_t terrain_hash) {
  const MaskRaster& m = s.explored;
  const double placement[] = {m.origin.x(), m.origin.y(), m.dx, m.dy, double(m.nx), double(m.ny)};
  const uint64_t key = fnv1aWords(placement, sizeof placement, base_key) | 1;
  bool whole = key != explored_layer_key || explored_drawn.size() != m.value.size();
  // tiles holding a cell that became explored (a cell that went back to unknown: all of them)
  const int tx = (o.width + kExploredTilePx - 1) / kExploredTilePx,
            ty = (o.height + kExploredTilePx - 1) / kExploredTilePx;
  std::vector<uint8_t> dirty(whole ? 0 : static_cast<size_t>(tx) * ty, 0);
  bool any = false;
  for (int iy = 0; iy < m.ny && !whole; ++iy)
    for (int ix = 0; ix < m.nx; ++ix) {
      const size_t i = static_cast<size_t>(iy) * m.nx + ix;
      const bool was = explored_drawn[i] != 0, is = m.value[i] != 0;
      if (was == is) continue;
      if (was) {
        whole = true;
        break;
      }
      // the cell's pixels, a pixel wider each way (pixel centres on its edges)
      const Vec2 a = L.toPixel(m.origin.x() + ix * m.dx, m.origin.y() + iy * m.dy);
      const Vec2 b = L.toPixel(m.origin.x() + (ix + 1) * m.dx, m.origin.y() + (iy + 1) * m.dy);
      const int x0 = std::clamp(int(std::floor(std::min(a.x(), b.x()))) - 1, 0, o.width - 1),
                x1 = std::clamp(int(std::ceil(std::max(a.x(), b.x()))) + 1, 0, o.width - 1),
                y0 = std::clamp(int(std::floor(std::min(a.y(), b.y()))) - 1, 0, o.height - 1),
                y1 = std::clamp(int(std::ceil(std::max(a.y(), b.y()))) + 1, 0, o.height - 1);
      for (int y = y0 / kExploredTilePx; y <= y1 / kExploredTilePx; ++y)
        for (int x = x0 / kExploredTilePx; x <= x1 / kExploredTilePx; ++x)
          dirty[static_cast<size_t>(y) * tx + x] = 1;
      any = true;
    }
  explored_drawn = m.value;
  explored_layer_key = key;
  if (!whole && !any) return;

  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_base);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_explored);
  build(s, L, o.layers, terrain_hash, Part::kExplored);
  if (whole) {
    glBlitFramebuffer(0, 0, o.width, o.height, 0, 0, o.width, o.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    drawInMap(L);
    return;
  }
  // each row of tiles in runs of dirty ones (x0, y0, x1, y1 in px)
  std::vector<std::array<int, 4>> runs;
  for (int y = 0; y < ty; ++y)
    for (int x = 0; x < tx;) {
      if (!dirty[static_cast<size_t>(y) * tx + x]) {
        ++x;
        continue;
      }
      int end = x;
      while (end < tx && dirty[static_cast<size_t>(y) * tx + end]) ++end;
      runs.push_back({x * kExploredTilePx, y * kExploredTilePx,
                      std::min(o.width, end * kExploredTilePx),
                      std::min(o.height, (y + 1) * kExploredTilePx)});
      x = end;
    }
  // every copy first, then every draw: a copy after a draw would make llvmpipe rasterize what
  // was drawn so far, once per run, where this way it rasterizes once
  for (const auto& [x0, y0, x1, y1] : runs)
    glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  // the mask stops at the map's edge, as in a whole picture (the margins are drawn over it)
  const std::array<int, 4> clip = mapClip(L);
  glEnable(GL_SCISSOR_TEST);
  for (const auto& [x0, y0, x1, y1] : runs) {
    const int cx0 = std::max(x0, clip[0]), cy0 = std::max(y0, clip[1]);
    const int cx1 = std::min(x1, clip[2]), cy1 = std::min(y1, clip[3]);
    if (cx1 <= cx0 || cy1 <= cy0) continue;
    glScissor(cx0, cy0, cx1 - cx0, cy1 - cy0);
    draw(o.width, o.height);
  }
  glDisable(GL_SCISSOR_TEST);
}

// Fills the batch with everything the scene shows, in layer order.
void Renderer::Impl::build(const Scene& s, const Layout& L, const LayerSet& layers,
                           uint64_t terrain_hash, Part what) {
  Batch& b = batch;
  b.clear();
  const bool base = what == Part::kAll || what == Part::kBase,
             explored = what == Part::kAll || what == Part::kExplored,
             over = what == Part::kAll || what == Part::kOverlays,
             header_text = what == Part::kAll || what == Part::kHeaderTime;
  const double k = L.px_scale;
  auto px = [&](double x) { return std::max(1.0, x * k); };  // a size in px at 1024, scaled

  if (base && layers.has("terrain") && !s.terrain.empty()) {
    const HeightRaster& r = s.terrain;
    const GLuint tex = terrainTexture(r, L.z_range, terrain_hash);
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
    b.texturedRect(Mode::kTextureAlpha, exploredTexture(m), lo, hi, {0, 0}, {1, 1}, kUnknown);
  }
  if (what == Part::kBase) fixedChrome(s, L, layers);
  if (over) overlays(s, L, layers);
  if (what == Part::kAll) fixedChrome(s, L, layers);
  if (over) scaleBar(L, layers);
  if (header_text) headerText(s, L, layers);
}

// Planner overlays, trajectory, vehicle, start and goal: what changes from frame to frame.
void Renderer::Impl::overlays(const Scene& s, const Layout& L, const LayerSet& layers) {
  Batch& b = batch;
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
      text(t.text, P(t.pos) + Vec2(px(kTextOffset), -px(kTextOffset)), t.size_px * k * 1.2, t.color,
           true);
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

// What stays the same from frame to frame around the map: the margins (the map's content stops at
// its edge: the planner's window, say, reaches past the terrain), the legend's colour bars and the
// header band with the scenario's name.
void Renderer::Impl::fixedChrome(const Scene& s, const Layout& L, const LayerSet& layers) {
  Batch& b = batch;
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
    text("z (m)", {x0, top - 0.8 * u}, small, kInk);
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
      text(formatNumber(z, step), {x0 + 2 * bar_w + 0.45 * u, y + 0.3 * small}, small, kInk);
    }
    // which bar is which: a bare "ground / path" under the pair read as a caption of both
    text("left: ground", {x0, top + bar_h + 1.2 * u}, small * 0.85, kInk);
    text("right: path", {x0, top + bar_h + 2.2 * u}, small * 0.85, kInk);
  }

  if (layers.has("header")) {
    b.rect({0, 0}, {double(L.width), L.header_h}, kHeaderBand);
    if (!s.header.scenario.empty())
      text(s.header.scenario, headerPen(L), headerFontPx(L), kHeaderText);
  }
}

double Renderer::Impl::labelFontPx(const Layout& L) {
  return std::max(double(kMinFontPx), 0.8 * L.unit);
}
double Renderer::Impl::headerFontPx(const Layout& L) {
  return std::max(double(kMinFontPx), 1.05 * L.unit);
}
Vec2 Renderer::Impl::headerPen(const Layout& L) {
  return Vec2(0.6 * L.unit, 0.5 * L.header_h + 0.35 * headerFontPx(L));
}

// The scale bar: a nice length near a fifth of the map width, bottom-left of the map.
void Renderer::Impl::scaleBar(const Layout& L, const LayerSet& layers) {
  if (!layers.has("legend")) return;
  Batch& b = batch;
  const double u = L.unit, small = labelFontPx(L);
  const double map_w_m = (L.map_px[2] - L.map_px[0]) / L.px_per_m;
  const double len_m = niceStep(map_w_m / 5, 1);
  const double len_px = len_m * L.px_per_m;
  const Vec2 o(L.map_px[0] + u, L.map_px[3] - u);
  const std::string label = formatNumber(len_m, len_m) + " m";
  const double box_w = std::max(len_px, textWidth(label, small)) + u;
  b.rect(o + Vec2(-0.5 * u, -1.9 * u), o + Vec2(box_w - 0.5 * u, 0.5 * u), kScaleBox);
  b.rect(o + Vec2(0, -0.35 * u), o + Vec2(0.5 * len_px, 0), kInk);
  b.rect(o + Vec2(0.5 * len_px, -0.35 * u), o + Vec2(len_px, 0), kWhite);
  b.polyline({o + Vec2(0, -0.35 * u), o + Vec2(len_px, -0.35 * u), o + Vec2(len_px, 0), o},
             std::vector<Color>(4, kInk), 1.0, true);
  text(label, o + Vec2(0, -0.6 * u), small, kInk);
}

// The header's time, outcome and extra text, after the scenario's name.
void Renderer::Impl::headerText(const Scene& s, const Layout& L, const LayerSet& layers) {
  if (!layers.has("header")) return;
  const double big = headerFontPx(L), u = L.unit;
  Vec2 pen = headerPen(L);
  const Header& h = s.header;
  auto part = [&](const std::string& str, const Color& c, bool draw) {
    if (str.empty()) return;
    pen.x() += (draw ? text(str, pen, big, c) : textWidth(str, big)) + 1.2 * u;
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

// ---------------------------------------------------------------------------------------------

Renderer::Renderer(const std::string& cache_dir) : impl_(std::make_unique<Impl>(cache_dir)) {}
Renderer::~Renderer() = default;
const std::string& Renderer::description() const { return impl_->ctx.description(); }
bool Renderer::hasFont() const { return impl_->font != nullptr; }

Image Renderer::render(const Scene& scene, const RenderOptions& o) {
  Image img;
  render(scene, o, img);
  return img;
}

void Renderer::render(const Scene& scene, const RenderOptions& o, Image& img) {
  constexpr int kMaxSide = 8192;
  if (o.width < 16 || o.height < 16 || o.width > kMaxSide || o.height > kMaxSide)
    throw std::invalid_argument("render: picture size " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) +
                                " out of range (expected 16..8192 per side)");
  Impl& m = *impl_;
  m.ctx.makeCurrent();
  m.ensureFramebuffer(o.width, o.height, o.msaa_samples);
  const Layout L = Layout::compute(scene, o.width, o.height);
  const uint64_t terrain_hash = Impl::terrainKey(scene.terrain, L.z_range);

  glViewport(0, 0, o.width, o.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glClearColor(kBackground.r, kBackground.g, kBackground.b, 1.0f);
  auto copy = [&](GLuint from, GLuint to) {
    // same size and format, no scaling: Mesa copies the memory
    glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
    glBlitFramebuffer(0, 0, o.width, o.height, 0, 0, o.width, o.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  };
  if (m.fbo_base) {
    // frames (no multisampling): the base layer is drawn once per terrain, layout and layer set
    uint64_t key = fnv1aWords(scene.obstacles.data(), scene.obstacles.size() * sizeof(ObstacleMark),
                              terrain_hash);
    const double layout[] = {L.view[0],
                             L.view[1],
                             L.view[2],
                             L.view[3],
                             L.map_px[0],
                             L.map_px[1],
                             L.px_per_m,
                             double(o.width),
                             double(o.height),
                             double(o.layers.has("terrain")),
                             double(o.layers.has("obstacles")),
                             double(o.layers.has("legend")),
                             double(o.layers.has("header"))};
    key = fnv1aWords(layout, sizeof layout, key);
    key = fnv1aWords(scene.header.scenario.data(), scene.header.scenario.size(), key) | 1;  // not 0
    if (key != m.base_key) {
      glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_base);
      glClear(GL_COLOR_BUFFER_BIT);
      m.build(scene, L, o.layers, terrain_hash, Part::kBase);
      m.draw(o.width, o.height);
      m.base_key = key;
    }
    GLuint under = m.fbo_base;
    if (o.layers.has("explored") && !scene.explored.empty()) {
      m.updateExploredLayer(scene, L, o, terrain_hash);
      under = m.fbo_explored;
    }
    copy(under, m.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    m.build(scene, L, o.layers, terrain_hash, Part::kOverlays);
    m.drawInMap(L);
    m.build(scene, L, o.layers, terrain_hash, Part::kHeaderTime);
    m.draw(o.width, o.height);
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_ms);
    glClear(GL_COLOR_BUFFER_BIT);
    m.build(scene, L, o.layers, terrain_hash, Part::kAll);
    m.draw(o.width, o.height);
    copy(m.fbo_ms, m.fbo);  // resolves the samples
  }
  // the picture is drawn upside down (row 0 at the top, see kVertexShader), so GL's bottom-up rows
  // read back straight into the image's top-down ones
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
  img.width = o.width;
  img.height = o.height;
  const size_t pixels = static_cast<size_t>(o.width) * o.height;
  img.rgb.resize(3 * pixels);
  // RGBA reads back as a copy of the framebuffer; Mesa repacks GL_RGB pixel by pixel (1.0 against
  // 0.4 ms + 0.1 for dropAlpha on a 1024² frame)
  m.readback.resize(4 * pixels);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, o.width, o.height, GL_RGBA, GL_UNSIGNED_BYTE, m.readback.data());
  dropAlpha(m.readback.data(), pixels, img.rgb.data());
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    char b[64];
    std::snprintf(b, sizeof b, "render: OpenGL error 0x%x", err);
    throw RenderError(b);
  }
}

}  // namespace hapsim::render
