#pragma once
// Colour maps for elevation: one muted for the terrain, one vivid for the driven trajectory
// (the paper's Fig. 5 colours the path by height).

#include "core/draw_list.h"

namespace hapsim::render {

/// Terrain colours for t in [0, 1] (low green → tan → brown → white); t is clamped.
Color terrainColor(double t);
/// Trajectory colours for t in [0, 1] (dark blue → magenta → orange → yellow); t is clamped.
Color trajectoryColor(double t);

}  // namespace hapsim::render
