#pragma once
// Terrains made from other terrains: a crop to a box (a small world around a few metres of
// interest, cheap to build in Bullet) and a vertical exaggeration (steeper versions of a real
// ground). Both keep obstacles as they are, moved with the ground.

#include <Eigen/Geometry>

#include "engine/terrain.h"

namespace hapsim::engine {

/// `t` cut to `box` (xy, m): a grid's sub-grid of every cell that meets the box (at least one
/// cell), or a mesh's triangles whose xy box meets it; the obstacles whose xy box meets it.
/// Source and friction are kept.
Terrain cropTerrain(const Terrain& t, const Eigen::AlignedBox2d& box);

/// Ground heights (mesh and grid) scaled by `k` about the lowest ground point; each obstacle keeps
/// its shape and moves up or down with the ground under its lowest vertex. k = 1 changes nothing.
void scaleHeights(Terrain& t, double k);

}  // namespace hapsim::engine
