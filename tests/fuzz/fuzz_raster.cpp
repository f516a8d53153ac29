// Fuzz target `raster`: bytes -> loadTerrain on a raster (GDAL open, band plan, frame, window,
// nodata fill, grid). The first byte picks the extension among kRasterExtensions (its value
// modulo their count); the rest is the file. Bad input must end in hapsim::InputError.

#include <cstdint>
#include <iterator>
#include <string>

#include "core/input_error.h"
#include "engine/terrain_io.h"
#include "engine/terrain_raster.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  constexpr size_t kCount = std::size(hapsim::engine::kRasterExtensions);
  const std::string path = hapsim::fuzz::writeInput(
      data + 1, size - 1, hapsim::engine::kRasterExtensions[data[0] % kCount]);
  hapsim::engine::TerrainLoadOptions opt;
  // a raster without georeferencing needs a size; georeferenced ones keep their own pixel size
  opt.raster.size = Eigen::Vector2d(20.0, 20.0);
  try {
    (void)hapsim::engine::loadTerrain(path, opt);
  } catch (const hapsim::InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
