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
#include "render/egl_context.h"
#include "render/font.h"
#include "render/layout.h"
#include "render/picture.h"
#include "render/style.h"
#include "render/tessellate.h"
#include "render/texture_source.h"

namespace hapsim::render {
namespace {

using Vec2 = Eigen::Vector2d;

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

// Side of the square tiles (px) in which a frame's explored layer is mended.
constexpr int kExploredTilePx = 32;

}  // namespace

// ---------------------------------------------------------------------------------------------

struct Renderer::Impl : TextureSource {
  EglContext ctx;
  GLuint program[kModes] = {}, vao = 0, vbo = 0;
  GLint u_size[kModes] = {}, u_tex[kModes] = {};
  // framebuffers: multisampled draw target resolved into a plain one for readback
  GLuint fbo_ms = 0, rb_ms = 0, fbo = 0, rb = 0;
  int fb_w = 0, fb_h = 0, fb_samples = -1;
  // cached textures
  GLuint terrain_tex = 0;
  uint64_t terrain_key = 0, frame_terrain_key = 0;  // the texture's key, the picture's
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

  uint32_t terrain(const HeightRaster& r, const Vec2& z_range) override {
    if (terrain_tex && frame_terrain_key == terrain_key) return terrain_tex;
    if (terrain_tex) glDeleteTextures(1, &terrain_tex);
    const std::vector<uint8_t> texels = terrainTexels(r, z_range);
    terrain_tex = makeTexture(r.nx, r.ny, GL_RGBA8, GL_RGBA, texels.data(), GL_LINEAR);
    terrain_key = frame_terrain_key;
    return terrain_tex;
  }

  // one byte per cell, 255 where unknown (drawn in Mode::kTextureAlpha in kUnknown): a run's mask
  // changes every frame, so its texture is updated in place while its size stays the same
  uint32_t explored(const MaskRaster& m) override {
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

  const GlyphAtlas* glyphs(int px, uint32_t& tex) override {
    if (!font) return nullptr;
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

  // fills the batch with `what` of the scene
  void build(const Scene& s, const Layout& L, const LayerSet& layers, Part what) {
    buildPicture(batch, *this, s, L, layers, what);
  }
  void updateExploredLayer(const Scene& s, const Layout& L, const RenderOptions& o);
  // draw() with the scissor on the map area (mapClip)
  void drawInMap(const Layout& L) {
    const std::array<int, 4> c = mapClip(L);
    glEnable(GL_SCISSOR_TEST);
    glScissor(c[0], c[1], std::max(0, c[2] - c[0]), std::max(0, c[3] - c[1]));
    draw(L.width, L.height);
    glDisable(GL_SCISSOR_TEST);
  }
};

// Brings fbo_explored to fbo_base with s.explored drawn over it. When only cells that were unknown
// became explored since the last call, only the tiles they touch are drawn again: the base copied
// back into each and the mask drawn over it with the scissor on the tile. A pixel's colour depends
// on its base pixel and its mask texel alone, so the mended layer equals one drawn whole.
void Renderer::Impl::updateExploredLayer(const Scene& s, const Layout& L, const RenderOptions& o) {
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
  build(s, L, o.layers, Part::kExplored);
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
  m.frame_terrain_key = terrain_hash;

  glViewport(0, 0, o.width, o.height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glClearColor(style::kBackground.r, style::kBackground.g, style::kBackground.b, 1.0f);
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
      m.build(scene, L, o.layers, Part::kBase);
      m.draw(o.width, o.height);
      m.base_key = key;
    }
    GLuint under = m.fbo_base;
    if (o.layers.has("explored") && !scene.explored.empty()) {
      m.updateExploredLayer(scene, L, o);
      under = m.fbo_explored;
    }
    copy(under, m.fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    m.build(scene, L, o.layers, Part::kOverlays);
    m.drawInMap(L);
    m.build(scene, L, o.layers, Part::kHeaderTime);
    m.draw(o.width, o.height);
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_ms);
    glClear(GL_COLOR_BUFFER_BIT);
    m.build(scene, L, o.layers, Part::kAll);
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
