#pragma once
// The planner's pictures of itself: tree, graph, hazards, candidates, window, subgoal and path as
// DrawList layers (core/draw_list.h), in the planner's default colours.

#include "core/draw_list.h"

namespace hapsim {
class MapView;
}  // namespace hapsim

namespace hapsim::planner {

class Hap;
struct Plan;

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
