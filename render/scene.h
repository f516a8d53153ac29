#pragma once
// render::Scene: everything one top-down picture shows, as plain data in world coordinates (m,
// Z up). render/ never sees engine types: the apps convert a Terrain to a HeightRaster, and the
// planner hands its state as a DrawList.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/draw_list.h"
#include "core/outcome.h"

namespace hapsim::render {

/// A regular raster of heights: sample (ix, iy) lies at origin + (ix * dx, iy * dy).
/// NaN marks "no ground here" (drawn as the background colour).
struct HeightRaster {
  int nx = 0, ny = 0;
  double dx = 1.0, dy = 1.0;         ///< sample spacing (m)
  Eigen::Vector2d origin{0.0, 0.0};  ///< world xy of sample (0, 0) (m)
  std::vector<float> z;              ///< z[iy * nx + ix] (m)
  bool empty() const { return nx < 2 || ny < 2; }
  float at(int ix, int iy) const { return z[static_cast<size_t>(iy) * nx + ix]; }
};

/// The explored mask: value[iy * nx + ix] = 0 unknown, 1 explored; cells are dx * dy with
/// cell (0, 0) covering [origin, origin + (dx, dy)).
struct MaskRaster {
  int nx = 0, ny = 0;
  double dx = 1.0, dy = 1.0;         ///< cell size (m)
  Eigen::Vector2d origin{0.0, 0.0};  ///< world xy of the corner of cell (0, 0) (m)
  std::vector<uint8_t> value;
  bool empty() const { return nx < 1 || ny < 1; }
};

/// One sample of the driven trajectory.
struct TrajectoryPoint {
  double t = 0;                ///< sim time (s)
  Eigen::Vector3d p{0, 0, 0};  ///< position (m)
};

/// The vehicle's footprint: a rectangle centred at xy, rotated by yaw.
struct Footprint {
  Eigen::Vector2d xy{0, 0};
  double yaw = 0;       ///< rad, counter-clockwise from +x
  double length = 1.0;  ///< along the heading (m)
  double width = 0.6;   ///< across (m)
};

/// A static obstacle seen from above: a circle that bounds its footprint.
struct ObstacleMark {
  Eigen::Vector2d xy{0, 0};
  double radius = 0.3;  ///< m
};

/// The text header at the top of the picture.
struct Header {
  std::string scenario;
  double time_s = -1;              ///< sim time shown; < 0 hides it
  std::optional<Outcome> outcome;  ///< none hides it
  std::string extra;               ///< anything else, e.g. "seed 3"
};

/// What one picture shows. Every part is optional; `layers` in RenderOptions picks what is drawn.
struct Scene {
  HeightRaster terrain;
  std::vector<ObstacleMark> obstacles;
  MaskRaster explored;
  std::vector<TrajectoryPoint> trajectory;
  std::optional<Footprint> vehicle;
  std::optional<Eigen::Vector3d> start;
  std::optional<Eigen::Vector3d> goal;
  DrawList overlays;  ///< planner layers ("tree", "graph", "hazards", …)
  Header header;
  /// World rectangle to show (m); when unset: the terrain's extent, else the extent of
  /// everything drawn.
  std::optional<Eigen::Vector4d> view;  ///< (xmin, ymin, xmax, ymax)
  /// Elevation range of the colour maps (m); when unset: the terrain's finite min..max.
  std::optional<Eigen::Vector2d> z_range;
};

}  // namespace hapsim::render
