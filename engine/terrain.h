#pragma once
// Terrain: the ground surface and static obstacles of a world, in hapsim's frame.
//
// Frame: right-handed, Z up, metres. Everything a loader returns is already converted to it
// (units, up axis, scale, offset applied). Ground is a triangle mesh; when the mesh is a regular
// grid (or came from a raster) `grid` holds the same surface as heights, so Bullet can use a
// btHeightfieldTerrainShape and rays can march the grid.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hapsim::engine {

/// A terrain holds at most this many obstacles: a LiDAR ray's target is an int16_t (obstacle
/// index + 1, engine/ray_caster.h). Loaders refuse more with an InputError.
inline constexpr int kMaxObstacles = 32766;

/// An indexed triangle mesh (vertices in metres).
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from above (+Z)
};

/// A regular height grid: nx * ny samples, sample (ix, iy) at origin + (ix * dx, iy * dy).
/// Triangulated as (ix,iy)-(ix+1,iy)-(ix+1,iy+1) and (ix,iy)-(ix+1,iy+1)-(ix,iy+1).
struct HeightGrid {
  int nx = 0, ny = 0;
  double dx = 0, dy = 0;         // sample spacing (m)
  Eigen::Vector2d origin{0, 0};  // world xy of sample (0, 0)
  std::vector<float> z;          // z[iy * nx + ix], metres
  float at(int ix, int iy) const { return z[static_cast<size_t>(iy) * nx + ix]; }
};

/// A static obstacle (tree, rock, …): a mesh in its own frame placed at a pose in the world.
struct Obstacle {
  std::string name;
  TriangleMesh mesh;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// What a raster loader found in the file (engine/terrain_raster.h); `terrain info` prints it.
struct RasterInfo {
  std::string driver;         // GDAL driver (GTiff, AAIGrid, PNG, BMP, ...)
  int width = 0, height = 0;  // pixels in the file
  std::string band_type;      // GDAL data type of the band read (Byte, UInt16, Float32, ...)
  std::string heights;        // "values" (the band holds heights) or "dn" (height_range)
  std::string crs;            // CRS name, "" when the file has none
  std::string frame;          // how file coordinates became metres (one line)
  double pixel_dx = 0, pixel_dy = 0;      // file pixel size in the local frame (m), before resample
  Eigen::Vector2d map_centre{0, 0};       // file coordinates (CRS units) of the local origin
  std::array<int, 4> window{0, 0, 0, 0};  // pixels read: column, row, columns, rows
  std::optional<double> nodata;           // value taken as nodata (declared or a known sentinel)
  long nodata_cells = 0;                  // cells in the window that were nodata and were filled
};

/// The terrain of one world.
struct Terrain {
  std::string source;  // file it came from, or "generated:<kind>"
  TriangleMesh ground;
  std::optional<HeightGrid> grid;  // set when ground is a regular grid
  std::vector<Obstacle> obstacles;
  double friction = 1.0;  // ground μ (combined with the wheel's μ by product, as Bullet does)
  int dropped_degenerate = 0;  // degenerate triangles the loader dropped (ground and obstacles)
  std::vector<std::string> warnings;  // one line each: what the loader dropped, ignored or fixed
  std::optional<RasterInfo> raster;   // set when the terrain came from a raster file
};

}  // namespace hapsim::engine
