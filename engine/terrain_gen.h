#pragma once
// Procedural terrains, seeded: the same options give the same Terrain (and, written with
// writeTerrain, the same file bytes) on every run. Ground is always a regular grid.
//
// Kinds (docs/terrain.md):
//   hills      — the paper's scenario 1: 32.32 x 32.47 m, ground 0.549–2.973 m, smooth hills
//   forest     — the paper's scenario 2: 43.76 x 43.79 m, ground 0.582–1.426 m, trees and rocks
//   ramp       — flat run-up, an incline of `angle_deg` over `length` m, a flat top; `width` wide
//   tilt_table — a `size` m square plate tilted by `angle_deg` about the x axis (a side slope
//                for a vehicle facing +x; 0 gives a flat plate for rigs that tilt gravity)
//   flat       — a `size` m square at z = 0
// Every kind is centred on the origin in x and y, except ramp: its incline starts at x = 0 and
// rises towards +x (centred in y).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/terrain.h"

namespace hapsim::engine {

/// The seed the committed assets (assets/terrain/) were generated with.
inline constexpr uint64_t kDefaultTerrainSeed = 1;

/// What to generate. Fields a kind does not use are ignored.
struct TerrainGenOptions {
  std::string kind = "hills";  // hills | forest | ramp | tilt_table | flat
  uint64_t seed = kDefaultTerrainSeed;
  // target grid spacing (m), adjusted so the extent is exact; unset: the kind's default
  // (forest 0.125 m, which keeps its file under 5 MB on ground this gentle; the rest 0.1 m)
  std::optional<double> resolution;
  double angle_deg = 20.0;  // ramp incline / tilt_table tilt (deg, 0–80)
  double length = 10.0;     // ramp: horizontal length of the incline (m)
  double width = 4.0;       // ramp: width (m)
  double size = 10.0;       // flat, tilt_table: side of the square (m)
};

/// The kinds generateTerrain() knows.
const std::vector<std::string>& terrainKinds();

/// Generates a terrain; throws hapsim::InputError naming the field for a bad option.
Terrain generateTerrain(const TerrainGenOptions& opt);

}  // namespace hapsim::engine
