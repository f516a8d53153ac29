#pragma once
// What a Scene shows, tessellated on the CPU into a Batch in layer order: the terrain quad, the
// obstacles, the explored mask, the planner's overlays, the trajectory, vehicle, start and goal,
// and the chrome (chrome.h). Also the terrain's hillshade texels. No GL: textures come from a
// TextureSource.

#include <cstdint>
#include <vector>

#include "render/layers.h"
#include "render/layout.h"
#include "render/scene.h"
#include "render/tessellate.h"
#include "render/texture_source.h"

namespace hapsim::render {

/// What a picture is drawn in: everything at once, or for the frame cache four parts, each over
/// the one before: what stays the same from frame to frame (background, terrain, obstacles, the
/// margins around the map with the legend and the header band), the explored mask (which only
/// grows, so it is mended where it changed), the overlays (clipped to the map, see mapClip) with
/// the scale bar, and the header's time and outcome.
enum class Part { kAll, kBase, kExplored, kOverlays, kHeaderTime };

/// Clears `b` and fills it with `part` of `s`.
void buildPicture(Batch& b, TextureSource& textures, const Scene& s, const Layout& L,
                  const LayerSet& layers, Part part);

/// Hillshaded, elevation-coloured RGBA texels, one per raster sample, row iy = 0 first (alpha 0
/// where z is NaN). Light from the north-west, 45 degrees up.
std::vector<uint8_t> terrainTexels(const HeightRaster& r, const Eigen::Vector2d& z_range);

}  // namespace hapsim::render
