#pragma once
// Terrain files: load any mesh assimp reads (OBJ, PLY, STL, COLLADA, glTF/GLB) into hapsim's frame
// (Z up, metres), and write a Terrain back through assimp's exporter. Raster files (heightmap
// images, DEMs) go to engine/terrain_raster.h by extension.
//
// Rules (docs/terrain.md has the long version):
// - Axes: COLLADA follows its <up_axis> (assimp turns it into Y up), glTF is Y up; OBJ, PLY and
//   STL are taken as Z up. `up_axis` overrides what the raw file coordinates are.
// - Units: COLLADA's <unit meter="…"> is honoured (assimp scales the root node); glTF is metres;
//   OBJ, PLY and STL are metres. `scale` multiplies on top of that.
// - Roles: a mesh is ground or part of an obstacle by the names inside the file only. A node
//   whose name marks an obstacle ("tree*", "rock*", "obstacle*", case-insensitive, or one of
//   `obstacle_names`), with everything below it, is one Obstacle; so is a mesh with such a name
//   under a plain node. `ground_names` wins over both and makes a node's subtree or a mesh ground.
//   The scene's root node is never matched: assimp names it, after the file for OBJ.
//   Everything else is ground.
// - Bad input throws hapsim::InputError with one line naming the file, the value and what was
//   expected. Degenerate triangles are dropped and counted, not an error, unless nothing is left.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/terrain.h"

namespace hapsim::engine {

/// Which axis of the file's coordinates points up.
enum class UpAxis {
  kAuto,  // the format's rule: COLLADA <up_axis>, glTF Y, OBJ/PLY/STL Z
  kY,     // raw coordinates are Y up (COLLADA's own <up_axis> is then ignored)
  kZ,     // raw coordinates are Z up (COLLADA's own <up_axis> is then ignored)
};

/// Options for raster terrains only (PNG, BMP, GeoTIFF, ESRI ASCII, ...; engine/terrain_raster.h).
struct RasterLoadOptions {
  /// x, y distance from the first to the last sample (m), as Gazebo's <size>; required for a
  /// raster without georeferencing, overrides the file's pixel size otherwise.
  std::optional<Eigen::Vector2d> size;
  /// heights (m) of pixel value 0 and of full scale (255, 65535) for unsigned 8/16-bit images.
  std::optional<Eigen::Vector2d> height_range;
  /// crop (min x, min y)-(max x, max y) in the raster's own frame (m), before scale and offset.
  std::optional<Eigen::AlignedBox2d> region;
  /// resample to this sample spacing (m), in the raster's own frame.
  std::optional<double> resample;
  bool any() const { return size || height_range || region || resample; }
};

/// Explicit overrides for loading; the defaults follow the file.
struct TerrainLoadOptions {
  double scale = 1.0;                     // multiplies coordinates after the file's own unit (> 0)
  UpAxis up_axis = UpAxis::kAuto;         // up axis of the raw file coordinates
  Eigen::Vector3d offset{0.0, 0.0, 0.0};  // added last, in hapsim's frame (m)
  RasterLoadOptions raster;               // rasters only; an error for a mesh file
  /// Glob patterns (globMatch()) of node and mesh names that make obstacles, on top of the
  /// built-in tree*/rock*/obstacle*; meshes only, an error for a raster.
  std::vector<std::string> obstacle_names;
  /// Glob patterns of node and mesh names that are ground; they win over obstacle_names and the
  /// built-in rule. Meshes only.
  std::vector<std::string> ground_names;
};

/// Whether `name` matches the glob `pattern` as a whole, ASCII case-insensitively: `*` matches
/// any run of characters (none included), `?` exactly one, every other character itself.
bool globMatch(std::string_view pattern, std::string_view name);

/// What a node or mesh name says about its role (loadTerrain's rule).
enum class MeshRole {
  kNone,      // nothing: a mesh is ground, a node leaves the decision to what is below it
  kGround,    // matches ground_names
  kObstacle,  // matches obstacle_names or the built-in tree*/rock*/obstacle*
};

/// The role `name` gives: ground_names first, then obstacle_names, then the built-in prefixes.
/// An empty name says nothing.
MeshRole nameRole(const std::string& name, const TerrainLoadOptions& opt);

/// A near-vertical ground triangle has a slope above this (deg).
inline constexpr double kVerticalSlopeDeg = 80.0;
/// Ground is not terrain-like when more than this fraction of its area is near-vertical.
inline constexpr double kMaxVerticalAreaFraction = 0.5;
/// Ground or obstacles wider, longer or taller than this are not terrain (m).
inline constexpr double kMaxTerrainExtentM = 100000.0;
/// A triangle is degenerate when twice its area is below this fraction of its longest edge squared
/// (its height is under ~1e-7 of its longest edge), or when it repeats a vertex.
inline constexpr double kDegenerateRatio = 1e-7;

/// Loads a terrain file (a mesh, or a raster by its extension: see isRasterPath()); throws
/// hapsim::InputError on bad input (one line naming `path`).
Terrain loadTerrain(const std::string& path, const TerrainLoadOptions& opt = {});

/// Writes a terrain through assimp's exporter; the format follows the extension: .ply (binary),
/// .stl (binary), .obj, .dae, .glb, .gltf. Formats that hold one unnamed mesh (.ply, .stl) refuse a
/// terrain with obstacles. glTF is written Y up, COLLADA with <up_axis>Z_UP, the rest Z up, all in
/// metres, so loadTerrain() reads the file back to the same terrain. Throws InputError on failure.
void writeTerrain(const Terrain& terrain, const std::string& path);

/// The regular grid that `mesh` is, if it is one: vertices on an nx * ny lattice (within float
/// tolerance, duplicates allowed), every quad split along our (ix,iy)-(ix+1,iy+1) diagonal.
std::optional<HeightGrid> detectGrid(const TriangleMesh& mesh);

/// The triangle mesh of a grid, triangulated as HeightGrid documents (vertex iy * nx + ix).
TriangleMesh gridMesh(const HeightGrid& grid);

}  // namespace hapsim::engine
