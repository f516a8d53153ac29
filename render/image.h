#pragma once
// An 8-bit RGB image (row 0 at the top) and its PNG file form.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hapsim::render {

/// Width x height RGB pixels, row-major, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< 3 * width * height bytes
  std::array<uint8_t, 3> pixel(int x, int y) const {
    const size_t i = 3 * (static_cast<size_t>(y) * width + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// Writes `image` as PNG (the "up" filter, igzip level 1: fast, see docs/render.md) to
/// "<path>.tmp" and renames it over `path`. Throws std::runtime_error naming the path on failure.
void writePng(const std::string& path, const Image& image);

/// Reads a PNG (any bit depth/colour type libpng can expand) as 8-bit RGB. Throws
/// std::runtime_error naming the path when the file is missing or not a PNG.
Image readPng(const std::string& path);

}  // namespace hapsim::render
