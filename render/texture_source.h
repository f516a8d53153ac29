#pragma once
// render::TextureSource: the textures a picture's batches refer to, asked for by the CPU side
// (picture, chrome) while it tessellates and made by the GL side, which keeps them between
// pictures. Texture names are plain numbers here, so the CPU side includes no GL header.

#include <Eigen/Core>
#include <cstdint>

#include "render/font.h"
#include "render/scene.h"

namespace hapsim::render {

class TextureSource {
 public:
  virtual ~TextureSource() = default;
  /// The hillshaded, elevation-coloured terrain (see terrainTexels) of `r` over `z_range`.
  virtual uint32_t terrain(const HeightRaster& r, const Eigen::Vector2d& z_range) = 0;
  /// The explored mask, one byte per cell: 255 where unknown, 0 where explored.
  virtual uint32_t explored(const MaskRaster& m) = 0;
  /// The glyph atlas of `size_px` with its texture in `texture`; nullptr when there is no font.
  virtual const GlyphAtlas* glyphs(int size_px, uint32_t& texture) = 0;
};

}  // namespace hapsim::render
