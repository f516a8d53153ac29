#pragma once
// Helpers for the terrain tests: a scratch folder per test process, small files written in place.

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace hapsim::test {

/// A fresh folder for this process's scratch files (removed and re-created on first use).
inline std::filesystem::path scratchDir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("hapsim_terrain_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes `text` to scratchDir()/name and returns the path.
inline std::string writeScratch(const std::string& name, const std::string& text) {
  const auto p = scratchDir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

/// The bytes of a file ("" when missing).
inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace hapsim::test
