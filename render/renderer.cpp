#include "render/renderer.h"

#include <iostream>
#include <stdexcept>
#include <string>

#include "render/egl_context.h"
#include "render/font.h"
#include "render/frame_cache.h"
#include "render/gl_backend.h"
#include "render/picture.h"
#include "render/style.h"
#include "render/tessellate.h"

namespace hapsim::render {

// Members in construction order: the context before anything that makes GL objects, and those
// destroyed before it.
struct Renderer::Impl {
  EglContext ctx;
  std::unique_ptr<Font> font;
  GlBackend gl;
  TextureCache textures;
  FrameCache frames;
  // the picture: drawn multisampled into `ms` and resolved into `out`, or drawn into `out`
  Framebuffer ms, out;
  Batch batch;

  explicit Impl(const std::string& cache_dir)
      : ctx(cache_dir), font(findFont()), textures(gl, font.get()), frames(gl) {}
  ~Impl() {
    gl.deleteFramebuffer(ms);
    gl.deleteFramebuffer(out);
  }

  static std::unique_ptr<Font> findFont() {
    const std::string path = Font::findDefault();
    if (!path.empty()) return std::make_unique<Font>(path);
    std::cerr << "render: no font found (install fonts-dejavu-core or set HAPSIM_FONT); pictures "
                 "have no text\n";
    return nullptr;
  }

  // `out` (and `ms` for samples > 0) at w x h
  void ensureTargets(int w, int h, int samples) {
    if (!out || out.width != w || out.height != h) {
      gl.deleteFramebuffer(out);
      out = gl.makeFramebuffer(w, h, 0);
    }
    if (samples == 0) {
      gl.deleteFramebuffer(ms);
    } else if (!ms || ms.width != w || ms.height != h || ms.samples != samples) {
      gl.deleteFramebuffer(ms);
      ms = gl.makeFramebuffer(w, h, samples);
    }
  }
};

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
  const int samples = m.gl.supportedSamples(o.msaa_samples);
  const bool cached = FrameCache::serves(o, samples);
  m.ensureTargets(o.width, o.height, cached ? 0 : samples);
  const Layout L = Layout::compute(scene, o.width, o.height);
  const uint64_t terrain_hash = terrainKey(scene.terrain, L.z_range);
  m.textures.setTerrainKey(terrain_hash);

  m.gl.beginPicture(o.width, o.height, style::kBackground);
  if (cached) {
    m.frames.draw(scene, L, o, terrain_hash, m.textures, m.batch, m.out);
  } else {
    const Framebuffer& target = m.ms ? m.ms : m.out;
    m.gl.clear(target);
    buildPicture(m.batch, m.textures, scene, L, o.layers, Part::kAll);
    m.gl.draw(m.batch, o.width, o.height);
    if (m.ms) m.gl.copy(m.ms, m.out);  // resolves the samples
  }
  m.gl.readback(m.out, img);
}

}  // namespace hapsim::render
