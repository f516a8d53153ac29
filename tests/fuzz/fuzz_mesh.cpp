// Fuzz target `mesh`: bytes -> loadTerrain (assimp import, scene walk, checks) -> the Bullet
// collision shapes a run builds from it. The first byte picks the format: o obj, p ply, s stl,
// d dae, g gltf, b glb (any other byte: its value modulo 6); the rest is the file. Bad input must
// end in hapsim::InputError, nothing else.

#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/input_error.h"
#include "engine/terrain_io.h"
#include "engine/terrain_shape.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

// formats by selector letter, in the order a non-letter byte indexes them
constexpr char kLetters[] = {'o', 'p', 's', 'd', 'g', 'b'};
constexpr const char* kExtensions[] = {".obj", ".ply", ".stl", ".dae", ".gltf", ".glb"};
constexpr int kFormats = 6;

std::string extensionFor(uint8_t selector) {
  for (int i = 0; i < kFormats; ++i)
    if (selector == static_cast<uint8_t>(kLetters[i])) return kExtensions[i];
  return kExtensions[selector % kFormats];
}

}  // namespace

// the reader's child process gets less CPU time than libFuzzer's -timeout (20 s in
// scripts/fuzz.sh), so an input that makes assimp loop ends as the product ends it: InputError
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("HAPSIM_MESH_CPU_S", "4", 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string path = hapsim::fuzz::writeInput(data + 1, size - 1, extensionFor(data[0]));
  try {
    const hapsim::engine::Terrain terrain = hapsim::engine::loadTerrain(path);
    hapsim::engine::TerrainCollision collision(terrain);
    (void)collision.obstacleCount();
  } catch (const hapsim::InputError&) {
    // the expected answer to bad input
  }
  return 0;
}
