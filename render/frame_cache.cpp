#include "render/frame_cache.h"

#include <algorithm>
#include <cmath>

#include "core/hash.h"
#include "render/picture.h"

namespace hapsim::render {

using Vec2 = Eigen::Vector2d;

uint64_t terrainKey(const HeightRaster& r, const Vec2& z_range) {
  uint64_t key = fnv1aWords(r.z.data(), r.z.size() * sizeof(float));
  const double meta[] = {double(r.nx), double(r.ny), r.dx, r.dy, z_range.x(), z_range.y()};
  return fnv1aWords(meta, sizeof meta, key);
}

// --- textures ---

TextureCache::~TextureCache() {
  for (auto& [size, t] : atlas_tex_) gl_.deleteTexture(t);
  gl_.deleteTexture(terrain_tex_);
  gl_.deleteTexture(explored_tex_);
}

uint32_t TextureCache::terrain(const HeightRaster& r, const Vec2& z_range) {
  if (terrain_tex_ && next_terrain_key_ == terrain_key_) return terrain_tex_;
  gl_.deleteTexture(terrain_tex_);
  const std::vector<uint8_t> texels = terrainTexels(r, z_range);
  terrain_tex_ = gl_.makeTexture(r.nx, r.ny, Texels::kRgbaLinear, texels.data());
  terrain_key_ = next_terrain_key_;
  return terrain_tex_;
}

uint32_t TextureCache::explored(const MaskRaster& m) {
  const uint64_t key =
      fnv1aWords(m.value.data(), m.value.size(), fnv1aWords(&m.nx, sizeof m.nx) ^ uint64_t(m.ny));
  if (explored_tex_ && key == explored_key_) return explored_tex_;
  explored_texels_.resize(m.value.size());
  for (size_t i = 0; i < m.value.size(); ++i) explored_texels_[i] = m.value[i] == 0 ? 255 : 0;
  if (explored_tex_ && m.nx == explored_w_ && m.ny == explored_h_) {
    gl_.updateAlphaTexture(explored_tex_, m.nx, m.ny, explored_texels_.data());
  } else {
    gl_.deleteTexture(explored_tex_);
    explored_tex_ = gl_.makeTexture(m.nx, m.ny, Texels::kAlphaNearest, explored_texels_.data());
    explored_w_ = m.nx, explored_h_ = m.ny;
  }
  explored_key_ = key;
  return explored_tex_;
}

const GlyphAtlas* TextureCache::glyphs(int size_px, uint32_t& texture) {
  if (!font_) return nullptr;
  const GlyphAtlas& a = font_->atlas(size_px);
  auto it = atlas_tex_.find(size_px);
  if (it == atlas_tex_.end())
    it = atlas_tex_
             .emplace(size_px,
                      gl_.makeTexture(a.width, a.height, Texels::kAlphaLinear, a.alpha.data()))
             .first;
  texture = it->second;
  return &a;
}

// --- the explored layer's tiles ---

std::vector<std::array<int, 4>> exploredTileRuns(const std::vector<uint8_t>& drawn,
                                                 const MaskRaster& m, const Layout& L, int w, int h,
                                                 bool& whole) {
  whole = whole || drawn.size() != m.value.size();
  const int tx = (w + kExploredTilePx - 1) / kExploredTilePx,
            ty = (h + kExploredTilePx - 1) / kExploredTilePx;
  std::vector<uint8_t> dirty(whole ? 0 : static_cast<size_t>(tx) * ty, 0);
  for (int iy = 0; iy < m.ny && !whole; ++iy)
    for (int ix = 0; ix < m.nx; ++ix) {
      const size_t i = static_cast<size_t>(iy) * m.nx + ix;
      const bool was = drawn[i] != 0, is = m.value[i] != 0;
      if (was == is) continue;
      if (was) {
        whole = true;
        break;
      }
      // the cell's pixels, a pixel wider each way (pixel centres on its edges)
      const Vec2 a = L.toPixel(m.origin.x() + ix * m.dx, m.origin.y() + iy * m.dy);
      const Vec2 b = L.toPixel(m.origin.x() + (ix + 1) * m.dx, m.origin.y() + (iy + 1) * m.dy);
      const int x0 = std::clamp(int(std::floor(std::min(a.x(), b.x()))) - 1, 0, w - 1),
                x1 = std::clamp(int(std::ceil(std::max(a.x(), b.x()))) + 1, 0, w - 1),
                y0 = std::clamp(int(std::floor(std::min(a.y(), b.y()))) - 1, 0, h - 1),
                y1 = std::clamp(int(std::ceil(std::max(a.y(), b.y()))) + 1, 0, h - 1);
      for (int y = y0 / kExploredTilePx; y <= y1 / kExploredTilePx; ++y)
        for (int x = x0 / kExploredTilePx; x <= x1 / kExploredTilePx; ++x)
          dirty[static_cast<size_t>(y) * tx + x] = 1;
    }
  std::vector<std::array<int, 4>> runs;
  if (whole) return runs;
  for (int y = 0; y < ty; ++y)
    for (int x = 0; x < tx;) {
      if (!dirty[static_cast<size_t>(y) * tx + x]) {
        ++x;
        continue;
      }
      int end = x;
      while (end < tx && dirty[static_cast<size_t>(y) * tx + end]) ++end;
      runs.push_back({x * kExploredTilePx, y * kExploredTilePx, std::min(w, end * kExploredTilePx),
                      std::min(h, (y + 1) * kExploredTilePx)});
      x = end;
    }
  return runs;
}

// --- the layers ---

FrameCache::~FrameCache() {
  gl_.deleteFramebuffer(base_);
  gl_.deleteFramebuffer(explored_);
}

void FrameCache::ensureLayers(int w, int h) {
  if (base_ && base_.width == w && base_.height == h) return;
  gl_.deleteFramebuffer(base_);
  gl_.deleteFramebuffer(explored_);
  base_key_ = explored_key_ = 0;
  base_ = gl_.makeFramebuffer(w, h, 0);
  explored_ = gl_.makeFramebuffer(w, h, 0);
}

// When only cells that were unknown became explored since the last call, only the tiles they
// touch are drawn again: the base copied back into each and the mask drawn over it with the
// scissor on the tile. A pixel's colour depends on its base pixel and its mask texel alone, so
// the mended layer equals one drawn whole.
void FrameCache::updateExplored(const Scene& s, const Layout& L, const RenderOptions& o,
                                TextureSource& textures, Batch& batch) {
  const MaskRaster& m = s.explored;
  const double placement[] = {m.origin.x(), m.origin.y(), m.dx, m.dy, double(m.nx), double(m.ny)};
  const uint64_t key = fnv1aWords(placement, sizeof placement, base_key_) | 1;
  bool whole = key != explored_key_;
  const std::vector<std::array<int, 4>> runs =
      exploredTileRuns(explored_drawn_, m, L, o.width, o.height, whole);
  explored_drawn_ = m.value;
  explored_key_ = key;
  if (!whole && runs.empty()) return;

  buildPicture(batch, textures, s, L, o.layers, Part::kExplored);
  if (whole) {
    gl_.copy(base_, explored_);
    gl_.drawClipped(batch, o.width, o.height, mapClip(L));
    return;
  }
  // every copy first, then every draw: a copy after a draw would make llvmpipe rasterize what
  // was drawn so far, once per run, where this way it rasterizes once
  for (const auto& [x0, y0, x1, y1] : runs) gl_.copy(base_, explored_, x0, y0, x1, y1);
  // the mask stops at the map's edge, as in a whole picture (the margins are drawn over it)
  const std::array<int, 4> clip = mapClip(L);
  for (const auto& [x0, y0, x1, y1] : runs) {
    const int cx0 = std::max(x0, clip[0]), cy0 = std::max(y0, clip[1]);
    const int cx1 = std::min(x1, clip[2]), cy1 = std::min(y1, clip[3]);
    if (cx1 <= cx0 || cy1 <= cy0) continue;
    gl_.drawClipped(batch, o.width, o.height, {cx0, cy0, cx1, cy1});
  }
}

void FrameCache::draw(const Scene& s, const Layout& L, const RenderOptions& o,
                      uint64_t terrain_hash, TextureSource& textures, Batch& batch,
                      const Framebuffer& target) {
  ensureLayers(o.width, o.height);
  // the base layer is drawn once per terrain, layout and layer set
  uint64_t key =
      fnv1aWords(s.obstacles.data(), s.obstacles.size() * sizeof(ObstacleMark), terrain_hash);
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
  key = fnv1aWords(s.header.scenario.data(), s.header.scenario.size(), key) | 1;  // not 0
  if (key != base_key_) {
    gl_.clear(base_);
    buildPicture(batch, textures, s, L, o.layers, Part::kBase);
    gl_.draw(batch, o.width, o.height);
    base_key_ = key;
  }
  const Framebuffer* under = &base_;
  if (o.layers.has("explored") && !s.explored.empty()) {
    updateExplored(s, L, o, textures, batch);
    under = &explored_;
  }
  gl_.copy(*under, target);
  buildPicture(batch, textures, s, L, o.layers, Part::kOverlays);
  gl_.drawClipped(batch, o.width, o.height, mapClip(L));
  buildPicture(batch, textures, s, L, o.layers, Part::kHeaderTime);
  gl_.draw(batch, o.width, o.height);
}

}  // namespace hapsim::render
