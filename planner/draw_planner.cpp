#include "planner/draw_planner.h"

#include <cmath>

#include "core/map_view.h"
#include "planner/hap.h"

namespace hapsim::planner {
namespace {
// drawing heights: unknown z is drawn at 0
Eigen::Vector3d at(const Eigen::Vector2f& p, float z) {
  return {p.x(), p.y(), std::isfinite(z) ? z : 0.0};
}
Eigen::Vector3d onMap(const Eigen::Vector2f& p, const MapView* map) {
  return at(p, map ? static_cast<float>(map->heightAt(p.cast<double>())) : 0.0f);
}
// marker sizes (px) and the subgoal ring radius (m)
constexpr float kRootPx = 7.0f, kVertexPx = 4.0f, kCandidatePx = 6.0f;
constexpr double kSubgoalRadius = 0.3;
}  // namespace

void drawTree(const Hap& hap, DrawList& out, const MapView* map) {
  const Tree& t = hap.tree();
  LineList edges{{}, palette::kTree, 1.0f, "tree"};
  for (NodeId v = 0; v < t.idBound(); ++v) {
    if (!t.alive(v) || t.node(v).parent == kNoNode) continue;
    edges.points.push_back(onMap(t.posf(t.node(v).parent), map));
    edges.points.push_back(onMap(t.posf(v), map));
  }
  out.lines.push_back(std::move(edges));
  if (!t.empty()) {
    out.points.push_back({{onMap(t.posf(t.root()), map)}, palette::kRoot, kRootPx, "tree"});
  }
}

void drawGraph(const Hap& hap, DrawList& out) {
  const HistoryGraph& g = hap.graph();
  LineList edges{{}, palette::kGraph, 1.5f, "graph"};
  for (const GraphEdge& e : g.edges()) {
    edges.points.push_back(at(g.vertex(e.a).p, g.vertex(e.a).z));
    edges.points.push_back(at(g.vertex(e.b).p, g.vertex(e.b).z));
  }
  PointSet verts{{}, palette::kGraph, kVertexPx, "graph"};
  for (VertexId v = 0; v < g.vertexCount(); ++v)
    verts.points.push_back(at(g.vertex(v).p, g.vertex(v).z));
  out.lines.push_back(std::move(edges));
  out.points.push_back(std::move(verts));
}

void drawHazards(const Hap& hap, DrawList& out) {
  for (const Hazard& h : hap.hazards().all())
    out.discs.push_back({at(h.p, 0.0f), h.radius, palette::kHazard, true, "hazards"});
}

void drawCandidates(const Hap& hap, DrawList& out, const MapView* map) {
  PointSet local{{}, palette::kCandidate, kCandidatePx, "candidates"};
  for (const Candidate& c : hap.candidates()) {
    if (!hap.tree().alive(c.node)) continue;
    local.points.push_back(onMap(hap.tree().posf(c.node.id), map));
  }
  PointSet global{{}, palette::kGlobalCandidate, kCandidatePx, "candidates"};
  const HistoryGraph& g = hap.graph();
  for (VertexId v = 0; v < g.vertexCount(); ++v) {
    const GraphVertex& gv = g.vertex(v);
    if ((gv.flags & HistoryGraph::kFrontier) && !hap.window().contains(gv.p.cast<double>()))
      global.points.push_back(at(gv.p, gv.z));
  }
  out.points.push_back(std::move(local));
  out.points.push_back(std::move(global));
}

void drawWindow(const Hap& hap, DrawList& out) {
  const Box2& w = hap.window();
  out.polylines.push_back({{{w.lo.x(), w.lo.y(), 0.0},
                            {w.hi.x(), w.lo.y(), 0.0},
                            {w.hi.x(), w.hi.y(), 0.0},
                            {w.lo.x(), w.hi.y(), 0.0}},
                           palette::kWindow,
                           1.5f,
                           true,
                           "window"});
}

void drawSubgoal(const Plan& plan, DrawList& out) {
  const Subgoal& s = plan.subgoal;
  if (s.kind == SubgoalKind::none) return;
  const Eigen::Vector3d c(s.xy.x(), s.xy.y(), 0.0);
  out.discs.push_back({c, kSubgoalRadius, palette::kSubgoal, false, "subgoal"});
  const char* name = s.kind == SubgoalKind::local    ? "local"
                     : s.kind == SubgoalKind::global ? "global"
                                                     : "goal";
  out.texts.push_back({c, name, palette::kSubgoal, 12.0f, "subgoal"});
}

void drawPath(const Plan& plan, DrawList& out) {
  if (plan.path.size() < 2) return;
  Polyline line{{}, palette::kPath, 3.0f, false, "path"};
  for (const Eigen::Vector3d& p : plan.path)
    line.points.push_back({p.x(), p.y(), std::isfinite(p.z()) ? p.z() : 0.0});
  out.polylines.push_back(std::move(line));
}

void drawPlanner(const Hap& hap, const Plan& plan, DrawList& out, const MapView* map) {
  drawWindow(hap, out);
  drawHazards(hap, out);
  drawGraph(hap, out);
  drawTree(hap, out, map);
  drawCandidates(hap, out, map);
  drawPath(plan, out);
  drawSubgoal(plan, out);
}

}  // namespace hapsim::planner
