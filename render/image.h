#pragma once
// An 8-bit RGB image (row 0 at the top) and its PNG file form.

#include <array>
#include <cstdint>
#include <memory>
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

/// Copies `pixels` RGBA pixels into `rgb` as RGB (alpha dropped); the two may not overlap.
/// glReadPixels does this for GL_RGB in a generic byte-by-byte loop; this is faster (SSSE3 where
/// the CPU has it, else plain copies; docs/render.md has the numbers).
void dropAlpha(const uint8_t* rgba, size_t pixels, uint8_t* rgb);

/// Writes images as PNG (the "up" filter, igzip level 1: fast, see docs/render.md) to
/// "<path>.tmp" and renames it over `path`. Throws std::runtime_error naming the path on failure.
///
/// Each band of kBandRows rows is deflated on its own (no history across bands, byte-aligned),
/// and the file joins the bands. A band whose pixels, and the row above it, are those of the
/// previous image written keeps its compressed bytes: a run's frames change about a third of
/// their rows from one to the next. A file holds the same bytes whatever was written before.
class PngWriter {
 public:
  static constexpr int kBandRows = 64;
  PngWriter();
  ~PngWriter();
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;
  void write(const std::string& path, const Image& image);
  /// Forgets the previous image: the next write() compresses every band.
  void reset();
  /// Bands of the last image, and how many of them write() compressed (the rest were kept).
  int bands() const;
  int bandsCompressed() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// PngWriter::write with a writer kept per thread.
void writePng(const std::string& path, const Image& image);

/// Reads a PNG (any bit depth/colour type libpng can expand) as 8-bit RGB. Throws
/// std::runtime_error naming the path when the file is missing or not a PNG.
Image readPng(const std::string& path);

}  // namespace hapsim::render
