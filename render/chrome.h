#pragma once
// The picture's chrome, tessellated on the CPU: text, the margins around the map, the legend
// panel (colour bars with ticks), the scale bar and the header band (scenario, time, outcome).

#include <Eigen/Core>
#include <string>

#include "render/layers.h"
#include "render/layout.h"
#include "render/scene.h"
#include "render/tessellate.h"
#include "render/texture_source.h"

namespace hapsim::render {

/// Text as glyph quads (Mode::kTextureAlpha) into a batch; draws nothing without a font.
class TextPainter {
 public:
  TextPainter(Batch& batch, TextureSource& textures) : batch_(batch), textures_(textures) {}
  /// Text with its baseline starting at `pen` (px, rounded to whole pixels); returns its width.
  /// `shadow`: a translucent black copy a pixel down and right first.
  double draw(const std::string& s, Eigen::Vector2d pen, double size_px, const Color& c,
              bool shadow = false);
  double width(const std::string& s, double size_px);

 private:
  const GlyphAtlas* atlas(double size_px, uint32_t& texture);
  Batch& batch_;
  TextureSource& textures_;
};

/// What stays the same from frame to frame around the map: the margins (the map's content stops
/// at its edge), the legend's colour bars and the header band with the scenario's name.
void fixedChrome(Batch& b, TextPainter& text, const Scene& s, const Layout& L,
                 const LayerSet& layers);
/// The scale bar: a nice length near a fifth of the map width, bottom-left of the map.
void scaleBar(Batch& b, TextPainter& text, const Layout& L, const LayerSet& layers);
/// The header's time, outcome and extra text, after the scenario's name.
void headerText(TextPainter& text, const Scene& s, const Layout& L, const LayerSet& layers);

/// 1, 2, 2.5 or 5 times a power of ten, near range / count.
double niceStep(double range, int count);
/// `v` with as many decimals as `step` needs (at most 3).
std::string formatNumber(double v, double step);

}  // namespace hapsim::render
