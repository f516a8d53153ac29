#pragma once
// Procedural terrains, seeded: the same options give the same Terrain (and, written with
// writeTerrain, the same file bytes) on every run. Ground is always a regular grid.
//
// Kinds (docs/terrain.md has each one's geometry in world coordinates):
//   hills       — the paper's scenario 1: 32.32 x 32.47 m, ground 0.549–2.973 m, smooth hills
//   forest      — the paper's scenario 2: 43.76 x 43.79 m, ground 0.582–1.426 m, trees and rocks
//   ramp        — flat run-up, an incline of `angle_deg` over `length` m, a flat top; `width` wide
//   tilt_table  — a `size` m square plate tilted by `angle_deg` about the x axis (a side slope
//                 for a vehicle facing +x; 0 gives a flat plate for rigs that tilt gravity)
//   flat        — a `size` m square at z = 0
//   pits        — a `size` m square at z = 0 (or rolling) with a count x count grid of square
//                 pits, vertical walls, flat floors at z = -depth, optional ramps down into them
//   terrace     — a stepped pyramid in x: `steps` vertical steps of `step_height` up to a central
//                 plateau and down again, optional smooth incline along the +y edge
//   knife_ridge — flat ground with a ridge along y at x = 0, flanks at `angle_deg`, optional pass
//                 at y = 0
//   boulders    — a `size` m square (flat or rolling) with `count` seeded boulders in the
//                 heightfield, clear discs at the centre and near the four corners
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

/// Grids hold at most this many samples (about 160 MB of heights, 8e7 triangles).
inline constexpr double kMaxGenSamples = 4e7;

/// What to generate. Fields a kind does not use are ignored (but still range-checked against
/// their own limits, so a bad value never passes silently). Unset optionals take the kind's
/// default.
struct TerrainGenOptions {
  std::string kind = "hills";  // one of terrainKinds()
  uint64_t seed = kDefaultTerrainSeed;
  // target grid spacing (m), adjusted so the extent is exact; unset: the kind's default
  // (forest 0.125 m, which keeps its file under 5 MB on ground this gentle; the rest 0.1 m)
  std::optional<double> resolution;
  // ramp incline / tilt_table tilt (deg, 0–80; unset 20) / knife_ridge flanks (deg, (0, 89];
  // unset 50)
  std::optional<double> angle_deg;
  double length = 10.0;  // ramp: horizontal length of the incline (m)
  double width = 4.0;    // ramp: width (m)
  // side of the square (m): flat, tilt_table (unset 10); pits, terrace, knife_ridge, boulders
  // (unset 30)
  std::optional<double> size;

  // pits, boulders: peak-to-peak height of the rolling top (m); 0 is flat at z = 0
  double amplitude = 0.0;
  // pits: pits per side of the grid (unset 1); boulders: boulders (unset 60)
  std::optional<int> count;

  // pits
  double pit_size = 5.0;  // side of each square pit (m)
  double depth = 2.0;     // floor at z = -depth (m)
  double ramp_deg = 0.0;  // incline of the ramp into each pit (deg); 0: no ramp

  // terrace
  int steps = 2;             // steps up to the plateau (and as many down)
  double step_height = 0.5;  // rise of each step (m)
  double ramp_width = 0.0;   // strip along the +y edge with a smooth incline instead (m); 0: none

  // knife_ridge
  double height = 3.0;       // crest above the ground (m)
  double crest_width = 0.0;  // flat top (m); 0: a sharp crest
  double pass_width = 0.0;   // gap at y = 0 cut down to the ground (m); 0: none

  // boulders
  double radius_min = 0.3, radius_max = 0.8;  // footprint radius (m)
  double height_min = 0.2, height_max = 0.6;  // height above the ground around them (m)
};

/// The kinds generateTerrain() knows.
const std::vector<std::string>& terrainKinds();

/// A bad option: the field it names, its value and what was expected.
struct TerrainGenProblem {
  std::string field;
  double value = 0;
  std::string expected;
};

/// The first bad option, or nullopt; generateTerrain() throws it as an InputError. Lets the
/// scenario schema point at the script line of the field.
std::optional<TerrainGenProblem> checkTerrainGen(const TerrainGenOptions& opt);

/// Generates a terrain; throws hapsim::InputError naming the field for a bad option.
Terrain generateTerrain(const TerrainGenOptions& opt);

}  // namespace hapsim::engine
