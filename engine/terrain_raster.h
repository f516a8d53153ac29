#pragma once
// Raster terrains: heightmap images (8/16-bit PNG, BMP) and DEMs (GeoTIFF, ESRI ASCII and the
// other rasters GDAL reads) as a regular HeightGrid, so the ground becomes a
// btHeightfieldTerrainShape. docs/terrain.md ("Rasters") has the long version.
//
// - Samples sit at pixel centres; the raster's own frame has x east (columns), y north (rows, the
//   first row of a north-up file is the largest y), metres, and its origin at the centre of the
//   whole file's samples. `region` and `resample` are given in that frame; scale and offset
//   (TerrainLoadOptions) are applied last.
// - Horizontal units: `size` when given (the samples span it, as Gazebo's <size>); else the
//   georeferencing: a projected CRS's linear unit, or a geographic CRS converted to a local
//   equirectangular frame about the file's centre with the CRS's ellipsoid radii (refused when
//   that stretches east-west distances by more than kMaxGeographicScaleError). A raster with
//   neither is refused.
// - Heights: unsigned 8/16-bit images with `height_range` map pixel value 0 and full scale onto
//   it; otherwise the band holds heights (band scale/offset and unit applied).
// - Nodata (the declared value, NaN/Inf, or a sentinel such as -32768, declared or not) is filled
//   by a membrane interpolation from the valid cells around it, never used as a height; a raster
//   that is mostly nodata is refused.
// - Bad input throws hapsim::InputError with one line naming the file, the value and what was
//   expected.

#include <string>

#include "engine/terrain.h"
#include "engine/terrain_io.h"

namespace hapsim::engine {

/// Extensions loadTerrain() hands to the raster loader (lowercase, with the dot).
inline constexpr const char* kRasterExtensions[] = {".png",   ".bmp", ".tif", ".tiff",
                                                    ".gtiff", ".asc", ".dem", ".hgt",
                                                    ".img",   ".bil", ".flt", ".vrt"};
/// A geographic raster is refused when the local equirectangular frame stretches east-west
/// distances by more than this fraction anywhere in what is loaded (|cos lat / cos lat0 - 1|).
inline constexpr double kMaxGeographicScaleError = 0.01;
/// Refused when more than this fraction of the loaded cells is nodata (filling would invent most
/// of the terrain; crop the valid part with `region`).
inline constexpr double kMaxNodataFraction = 0.5;
/// Most pixels read from a file at once (the region's window): 2^25, 256 MB as doubles.
inline constexpr long kMaxRasterReadSamples = 1L << 25;
/// Most samples in the grid after resampling: 2^22, about 2048 x 2048 (8.4M triangles).
inline constexpr long kMaxRasterGridSamples = 1L << 22;
/// A raster wider or longer than this (m) is refused (meshes stop at kMaxTerrainExtentM; a
/// raster's units are known, so only absurd sizes are refused).
inline constexpr double kMaxRasterExtentM = 1.0e6;
/// Jacobi sweeps that relax filled nodata cells towards the membrane (Laplace) surface.
inline constexpr int kNodataRelaxSweeps = 200;
/// RGB images are accepted as greyscale when their channels differ by at most this fraction of
/// full scale (heights come from the first channel, as Gazebo reads them).
inline constexpr double kMaxGreySpread = 0.02;

/// True when `path`'s extension is one of kRasterExtensions (case-insensitive).
bool isRasterPath(const std::string& path);

/// Loads a raster terrain (see the file comment); throws hapsim::InputError on bad input.
Terrain loadRasterTerrain(const std::string& path, const TerrainLoadOptions& opt = {});

}  // namespace hapsim::engine
