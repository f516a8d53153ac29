#pragma once
// Shared by the fuzz targets: the loaders take file paths, so each input is written to a file in
// a folder of this process's own, named with the extension the input's first byte picks.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

namespace hapsim::fuzz {

/// This process's scratch folder (made once, under $TMPDIR or /tmp).
inline const std::string& scratchDir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/hapsim-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) std::abort();
    return pattern;
  }();
  return dir;
}

/// Writes `size` bytes to scratchDir()/input<ext> and returns the path.
inline std::string writeInput(const uint8_t* data, size_t size, const std::string& ext) {
  const std::string path = scratchDir() + "/input" + ext;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) std::abort();
  return path;
}

}  // namespace hapsim::fuzz
