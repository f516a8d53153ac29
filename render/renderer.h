#pragma once
// render::Renderer: draws a Scene top-down (orthographic, +y up on the picture) into an offscreen
// framebuffer of a headless GL 3.3 core context and reads it back as an Image.
//
// Picture layout: a header band on top, a legend panel on the right, the map in the rest with
// equal scale on both axes. Sizes given in px (line widths, point sizes, text) are pixels of a
// 1024-high picture and scale with the picture's height.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "render/image.h"
#include "render/layers.h"
#include "render/scene.h"

namespace hapsim::render {

/// How to draw one picture.
struct RenderOptions {
  int width = 1024, height = 1024;  ///< px
  LayerSet layers;                  ///< what to draw (default: everything)
  int msaa_samples = 4;             ///< multisampling for smooth edges; 0 = none
};

/// The terrain's finite elevation min..max (m), widened to 1 m when flat; none when the raster
/// has no finite sample. A Scene without a z_range is coloured over this.
std::optional<Eigen::Vector2d> terrainElevationRange(const HeightRaster& terrain);

/// Where things land in the picture. Pure arithmetic (no GL): tests and callers use it to find
/// the pixel of a world point.
struct Layout {
  int width = 0, height = 0;           ///< picture size (px)
  double unit = 16;                    ///< base size: height / 64 (px)
  double px_scale = 1;                 ///< height / 1024: scales sizes given in px
  double header_h = 0;                 ///< header band height (px)
  double legend_w = 0;                 ///< legend panel width (px)
  Eigen::Vector4d map_px{0, 0, 0, 0};  ///< map area (x0, y0, x1, y1), px, y down
  Eigen::Vector4d view{0, 0, 1, 1};    ///< world rectangle shown (xmin, ymin, xmax, ymax), m
  double px_per_m = 1;
  Eigen::Vector2d z_range{0, 1};  ///< elevation range of the colour maps (m)

  /// Continuous picture coordinates (px, x right, y down) of world point (x, y).
  Eigen::Vector2d toPixel(double x, double y) const;
  /// Layout of `scene` in a width x height picture.
  static Layout compute(const Scene& scene, int width, int height);
};

/// A headless renderer. Construction creates the EGL context (throws RenderError when there is
/// none); one Renderer per thread. Keeps the terrain texture between frames of the same terrain.
class Renderer {
 public:
  /// `cache_dir`: Mesa's shader cache when MESA_SHADER_CACHE_DIR is unset (empty: /tmp/…).
  explicit Renderer(const std::string& cache_dir = "");
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene` and returns the picture. Throws std::invalid_argument on a bad size.
  Image render(const Scene& scene, const RenderOptions& options = {});
  /// The same into `out`, whose pixel buffer is reused: a run's frames skip a fresh megabyte
  /// allocation (page faults, zeroing) each.
  void render(const Scene& scene, const RenderOptions& options, Image& out);
  /// The GL renderer, version and EGL path, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core
  /// Profile) Mesa 22.3.6, via surfaceless".
  const std::string& description() const;
  /// True when text is drawn (a font was found; see Font::findDefault()).
  bool hasFont() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hapsim::render
