#pragma once
// render::Layout: where the header band, the legend panel and the map land in a picture, and the
// pixel of a world point. Pure arithmetic on the CPU (no GL), shared by the renderer and tests.

#include <Eigen/Core>
#include <array>
#include <optional>

#include "render/scene.h"

namespace hapsim::render {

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

/// The map area in whole pixels (x0, y0, x1, y1, y down): what the margins leave, and the clip
/// of a frame's explored layer and overlays.
std::array<int, 4> mapClip(const Layout& layout);

}  // namespace hapsim::render
