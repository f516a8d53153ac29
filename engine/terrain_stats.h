#pragma once
// TerrainStats: what `hapsim terrain info` reports about a terrain.

#include <Eigen/Core>

#include "engine/terrain.h"

namespace hapsim::engine {

/// Summary of a terrain's ground and obstacles (all lengths in m, angles in degrees).
struct TerrainStats {
  Eigen::Vector2d min_xy{0, 0}, max_xy{0, 0};  // ground extent in x, y
  double z_min = 0, z_max = 0;                 // ground height range
  long vertices = 0, triangles = 0;            // ground
  double area_m2 = 0;                          // ground surface area
  // slope of each ground triangle from horizontal, weighted by triangle area
  double slope_mean_deg = 0, slope_median_deg = 0, slope_p95_deg = 0, slope_max_deg = 0;
  int dropped_degenerate = 0;  // triangles the loader dropped
  int obstacles = 0;
  long obstacle_triangles = 0;
  bool grid = false;  // ground is a regular grid (becomes a heightfield)
  int grid_nx = 0, grid_ny = 0;
  double grid_dx = 0, grid_dy = 0;

  Eigen::Vector2d size() const { return max_xy - min_xy; }
};

/// Computes the stats of `t`.
TerrainStats terrainStats(const Terrain& t);

}  // namespace hapsim::engine
