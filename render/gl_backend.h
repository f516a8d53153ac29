#pragma once
// render::GlBackend: the GL side of the renderer in a current headless GL 3.3 core context: the
// shader programs (one per Mode), the vertex buffer a Batch is uploaded into, textures,
// framebuffers, copies between them and the readback into an Image. Object names are plain
// numbers here, so including this header brings in no GL header.

#include <array>
#include <cstdint>
#include <vector>

#include "render/image.h"
#include "render/tessellate.h"

namespace hapsim::render {

/// A colour renderbuffer and the framebuffer it is attached to; samples > 0: multisampled.
struct Framebuffer {
  uint32_t fbo = 0, renderbuffer = 0;
  int width = 0, height = 0, samples = 0;
  explicit operator bool() const { return fbo != 0; }
};

/// How a texture's texels are stored and sampled.
enum class Texels { kRgbaLinear, kAlphaLinear, kAlphaNearest };

class GlBackend {
 public:
  /// Compiles the programs and makes the vertex buffer; the context must be current. Throws
  /// RenderError when a shader does not compile or link.
  GlBackend();
  ~GlBackend();
  GlBackend(const GlBackend&) = delete;
  GlBackend& operator=(const GlBackend&) = delete;

  /// `requested` samples clamped to what the GL supports (0: no multisampling).
  int supportedSamples(int requested) const;
  /// Throws RenderError when it cannot be complete.
  Framebuffer makeFramebuffer(int w, int h, int samples);
  void deleteFramebuffer(Framebuffer& f);

  /// A w x h texture from rows of `data` (4 bytes a texel for kRgbaLinear, else 1), clamped at
  /// the edges.
  uint32_t makeTexture(int w, int h, Texels kind, const void* data);
  /// Replaces all texels of a one-byte-a-texel texture made w x h.
  void updateAlphaTexture(uint32_t texture, int w, int h, const void* data);
  void deleteTexture(uint32_t& texture);

  /// The state every picture is drawn in: a w x h viewport, "over" blending of straight-alpha
  /// colours, no depth test or culling, `clear` as the colour clear() fills with.
  void beginPicture(int w, int h, const Color& clear);
  /// Draws into `f` from now on.
  void bind(const Framebuffer& f);
  void clear(const Framebuffer& f);
  /// Copies rectangle (x0, y0)..(x1, y1) of `from` into the same place of `to` (same size and
  /// format, no scaling: Mesa copies the memory; from multisampled to plain it resolves). Leaves
  /// `to` bound for drawing.
  void copy(const Framebuffer& from, const Framebuffer& to, int x0, int y0, int x1, int y1);
  void copy(const Framebuffer& from, const Framebuffer& to) {
    copy(from, to, 0, 0, to.width, to.height);
  }
  /// Draws `batch` into the bound framebuffer of a w x h picture.
  void draw(const Batch& batch, int w, int h);
  /// The same, only inside the rectangle `clip` (x0, y0, x1, y1 in picture px).
  void drawClipped(const Batch& batch, int w, int h, const std::array<int, 4>& clip);
  /// Reads `f` back into `out` (RGB, row 0 at the top); throws RenderError on any GL error
  /// since the last call.
  void readback(const Framebuffer& f, Image& out);

 private:
  uint32_t program_[kModes] = {}, vao_ = 0, vbo_ = 0;
  int u_size_[kModes] = {}, u_tex_[kModes] = {};
  std::vector<uint8_t> rgba_;  // the picture as RGBA, before dropAlpha
};

}  // namespace hapsim::render
