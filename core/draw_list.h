#pragma once
// DrawList: an abstract scene in world coordinates (m). Logic fills it (the planner's pictures of
// itself: planner/draw_planner.h); only render/ turns it into pixels. Plain structs, no GL.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hapsim {

/// Linear RGBA, each in [0, 1].
struct Color {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;
};

/// Independent segments: points[2i] - points[2i+1].
struct LineList {
  std::vector<Eigen::Vector3d> points;
  Color color;
  float width_px = 1.0f;
  std::string layer;  ///< e.g. "tree", "graph"
};

/// A connected polyline.
struct Polyline {
  std::vector<Eigen::Vector3d> points;
  Color color;
  float width_px = 2.0f;
  bool closed = false;
  std::string layer;
};

/// Dots of one colour and size.
struct PointSet {
  std::vector<Eigen::Vector3d> points;
  Color color;
  float size_px = 4.0f;
  std::string layer;
};

/// A circle in the xy plane at height centre.z.
struct Disc {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.1;  ///< m
  Color color;
  bool filled = true;
  std::string layer;
};

/// A label anchored at a world point.
struct Text {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  std::string text;
  Color color;
  float size_px = 12.0f;
  std::string layer;
};

struct DrawList {
  std::vector<LineList> lines;
  std::vector<Polyline> polylines;
  std::vector<PointSet> points;
  std::vector<Disc> discs;
  std::vector<Text> texts;

  void clear();
  /// Appends everything in `other`.
  void append(const DrawList& other);
  bool empty() const {
    return lines.empty() && polylines.empty() && points.empty() && discs.empty() && texts.empty();
  }
};

}  // namespace hapsim
