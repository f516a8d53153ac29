#pragma once
// The terrains of a validation, built once per process: the terrain itself (loaded or generated,
// with its obstacles and z_scale), a ray caster on it, and the true height map that edges are
// drawn and judged on.

#include <Eigen/Core>
#include <cstddef>
#include <memory>

#include "core/grid_map.h"
#include "engine/ray_caster.h"
#include "engine/terrain.h"
#include "scenarios/validation/spec.h"

namespace hapsim::scenarios {

/// A terrain loaded for validation: the terrain, its ray caster and the true height map.
struct ValidationTerrain {
  engine::Terrain terrain;
  std::unique_ptr<engine::RayCaster> caster;
  /// The true terrain as a MapView: the highest surface (ground or obstacle) at every cell centre,
  /// over the whole extent, at the elevation map's resolution.
  std::unique_ptr<GridMap> truth;
  Eigen::Vector2d min_xy{0, 0}, max_xy{0, 0};
};

/// Builds terrain `index` of the spec (load or generate, obstacles, z_scale, caster, truth).
ValidationTerrain buildValidationTerrain(const ValidateSpec& spec, size_t index);

}  // namespace hapsim::scenarios
