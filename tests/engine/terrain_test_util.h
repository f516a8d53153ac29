#pragma once
// Helpers for the terrain tests: a scratch folder per test process, small files written in place.

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace hapsim::test {

/// A fresh folder for this process's scratch files, removed again when the process exits.
inline std::filesystem::path scratchDir() {
  struct Dir {
    std::filesystem::path path;
    Dir()
        : path(std::filesystem::temp_directory_path() /
               ("hapsim_terrain_test_" + std::to_string(::getpid()))) {
      std::filesystem::remove_all(path);
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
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
