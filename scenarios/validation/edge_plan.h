#pragma once
// The validation's edge sample, drawn once and written to plan.json: directed edges of one
// planner step on the true terrains, stratified by true max slope x roughness so that steep and
// rough edges, rare on real ground, weigh as much as flat ones.

#include <Eigen/Core>
#include <vector>

#include "scenarios/validation/spec.h"
#include "scenarios/validation/terrain.h"

namespace hapsim::scenarios {

/// One directed edge of the sample.
struct PlannedEdge {
  int id = 0;       // 0-based, the order of plan.json
  int terrain = 0;  // index into spec.terrains
  Eigen::Vector2d a{0, 0}, b{0, 0};
  double heading = 0;         // rad
  double true_max_slope = 0;  // ratio, checkEdge on the true map (strip lines and cross slope)
  double true_slope_sum = 0;  // Σℓ, likewise
  double roughness = 0;       // RMS of the strip's true heights off their plane (m)
  int slope_bin = 0, roughness_bin = 0;
};

/// The stratified sample: candidates drawn (seeded) on the terrains in turn, binned by true max
/// slope x roughness, then taken one per stratum in turn until spec.count edges.
struct EdgePlan {
  std::vector<PlannedEdge> edges;
  long long candidates_drawn = 0;
  std::vector<int> stratum_candidates;  // candidates per stratum (slope-major)
};

/// Draws the plan; `terrains[i]` is spec.terrains[i] built.
EdgePlan planEdges(const ValidateSpec& spec, const std::vector<const ValidationTerrain*>& terrains);

}  // namespace hapsim::scenarios
