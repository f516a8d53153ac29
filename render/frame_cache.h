#pragma once
// What the renderer keeps between pictures. TextureCache: the terrain's texture (until the
// terrain or its colour range changes), the explored mask's and the glyph atlases'. FrameCache:
// for a run's frames, the layers that change slowly or not at all, drawn once and copied under
// each frame (RenderOptions::frame_cache turns it on).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "render/font.h"
#include "render/gl_backend.h"
#include "render/layout.h"
#include "render/renderer.h"
#include "render/tessellate.h"
#include "render/texture_source.h"

namespace hapsim::render {

/// Hash of a terrain raster and its colour range: the key of its texture and of the base layer.
uint64_t terrainKey(const HeightRaster& r, const Eigen::Vector2d& z_range);

class TextureCache : public TextureSource {
 public:
  /// `font` may be null (no text); both must outlive the cache.
  TextureCache(GlBackend& gl, Font* font) : gl_(gl), font_(font) {}
  ~TextureCache() override;
  TextureCache(const TextureCache&) = delete;
  TextureCache& operator=(const TextureCache&) = delete;

  /// The terrainKey() of the picture being drawn: terrain() remakes its texture when it changes.
  void setTerrainKey(uint64_t key) { next_terrain_key_ = key; }
  uint32_t terrain(const HeightRaster& r, const Eigen::Vector2d& z_range) override;
  /// Updated in place while the mask's size stays the same (a run's mask changes every frame).
  uint32_t explored(const MaskRaster& m) override;
  const GlyphAtlas* glyphs(int size_px, uint32_t& texture) override;

 private:
  GlBackend& gl_;
  Font* font_;
  uint32_t terrain_tex_ = 0;
  uint64_t terrain_key_ = 0, next_terrain_key_ = 0;
  uint32_t explored_tex_ = 0;
  uint64_t explored_key_ = 0;
  int explored_w_ = 0, explored_h_ = 0;
  std::vector<uint8_t> explored_texels_;
  std::map<int, uint32_t> atlas_tex_;
};

/// Side of the square tiles (px) in which a frame's explored layer is mended.
constexpr int kExploredTilePx = 32;

/// The rectangles (x0, y0, x1, y1 in px, y down) of a w x h picture to draw the explored layer
/// again in when the mask went from `drawn` to `m`: runs of 32 px tiles, row by row, that hold a
/// cell that became explored, a pixel of slack around each cell. Sets `whole` when the layer must
/// be drawn whole instead (a cell went back to unknown, or the sizes differ).
std::vector<std::array<int, 4>> exploredTileRuns(const std::vector<uint8_t>& drawn,
                                                 const MaskRaster& m, const Layout& L, int w, int h,
                                                 bool& whole);

/// A run's frames drawn in layers: the base (Part::kBase) drawn once and kept while its key
/// (terrain, obstacles, layout, layers, scenario name) stays the same; over it the explored mask,
/// kept and mended tile by tile where cells became explored; over that, drawn afresh in every
/// frame, the overlays and the header's time. A frame equals the same scene drawn whole without
/// multisampling.
class FrameCache {
 public:
  /// Whether `options` are drawn over the cached layers: asked for, and without multisampling
  /// (`samples`: what the GL gives for options.msaa_samples), as the layers are kept unsampled.
  static bool serves(const RenderOptions& options, int samples) {
    return options.frame_cache && samples == 0;
  }

  explicit FrameCache(GlBackend& gl) : gl_(gl) {}
  ~FrameCache();
  FrameCache(const FrameCache&) = delete;
  FrameCache& operator=(const FrameCache&) = delete;

  /// Draws `s` into `target` (plain, options' size) over the kept layers, bringing them up to
  /// date first. `textures` has the terrain key `terrain_hash` set; `batch` is scratch.
  void draw(const Scene& s, const Layout& L, const RenderOptions& o, uint64_t terrain_hash,
            TextureSource& textures, Batch& batch, const Framebuffer& target);

 private:
  void ensureLayers(int w, int h);
  void updateExplored(const Scene& s, const Layout& L, const RenderOptions& o,
                      TextureSource& textures, Batch& batch);

  GlBackend& gl_;
  Framebuffer base_, explored_;
  uint64_t base_key_ = 0;
  // the explored layer was drawn for explored_key_ (the base key and the mask's placement) and
  // the mask explored_drawn_
  uint64_t explored_key_ = 0;
  std::vector<uint8_t> explored_drawn_;
};

}  // namespace hapsim::render
