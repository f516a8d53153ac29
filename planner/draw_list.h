#pragma once
// planner::DrawList: an abstract scene in world coordinates (m). Logic fills it; only render/
// turns it into pixels. Plain structs, no GL.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hapsim {
class MapView;
}  // namespace hapsim

namespace hapsim::planner {

class Hap;
struct Plan;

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

/// Default colours of the planner layers.
namespace palette {
inline constexpr Color kTree{0.95f, 0.80f, 0.20f, 0.8f};
inline constexpr Color kGraph{0.20f, 0.45f, 0.95f, 0.9f};
inline constexpr Color kHazard{0.90f, 0.15f, 0.15f, 0.35f};
inline constexpr Color kCandidate{0.20f, 0.85f, 0.35f, 1.0f};
inline constexpr Color kGlobalCandidate{0.10f, 0.60f, 0.90f, 1.0f};
inline constexpr Color kSubgoal{1.00f, 0.30f, 0.90f, 1.0f};
inline constexpr Color kPath{0.60f, 0.20f, 0.80f, 1.0f};
inline constexpr Color kWindow{0.20f, 0.80f, 0.30f, 0.8f};
inline constexpr Color kRoot{1.0f, 1.0f, 1.0f, 1.0f};
}  // namespace palette

/// Tree edges (layer "tree") and the root (a white dot). Heights come from `map` when given
/// (the tree stores none), else 0.
void drawTree(const Hap& hap, DrawList& out, const MapView* map = nullptr);
/// Graph edges and vertices (layer "graph").
void drawGraph(const Hap& hap, DrawList& out);
/// Hazard bubbles (layer "hazards").
void drawHazards(const Hap& hap, DrawList& out);
/// Local candidates (green) and global frontier vertices (blue) (layer "candidates").
void drawCandidates(const Hap& hap, DrawList& out, const MapView* map = nullptr);
/// The sliding window outline (layer "window").
void drawWindow(const Hap& hap, DrawList& out);
/// The current subgoal with its kind as text (layer "subgoal").
void drawSubgoal(const Plan& plan, DrawList& out);
/// The planned path (layer "path").
void drawPath(const Plan& plan, DrawList& out);
/// All of the above.
void drawPlanner(const Hap& hap, const Plan& plan, DrawList& out, const MapView* map = nullptr);

}  // namespace hapsim::planner
