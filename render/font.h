#pragma once
// Text rasterizing with FreeType from a TrueType font of Debian's fonts-dejavu-core: each pixel
// size gets a glyph atlas (printable ASCII) that the renderer draws as textured quads.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace hapsim::render {

/// One glyph's place in the atlas and its metrics (px).
struct Glyph {
  int x = 0, y = 0, w = 0, h = 0;  ///< rectangle in the atlas
  int left = 0, top = 0;           ///< bitmap offset from the pen (top: up from the baseline)
  int advance = 0;                 ///< pen advance
};

/// Printable ASCII glyphs of one pixel size in one 8-bit coverage image.
struct GlyphAtlas {
  int size_px = 0;
  int width = 0, height = 0;
  std::vector<uint8_t> alpha;       ///< width * height coverage, row 0 at the top
  std::array<Glyph, 95> glyphs{};   ///< characters 32..126
  int ascender = 0, descender = 0;  ///< px above / below (negative) the baseline
  /// The glyph of `c`; '?' for characters outside printable ASCII.
  const Glyph& glyph(char c) const;
  /// Width of `text` in px.
  int textWidth(const std::string& text) const;
};

/// A font file with an atlas per pixel size (built on first use).
class Font {
 public:
  /// The first that exists: $HAPSIM_FONT, then DejaVu Sans from fonts-dejavu-core. Empty if none.
  static std::string findDefault();
  /// Loads `path`; throws std::runtime_error naming it when FreeType cannot read it.
  explicit Font(const std::string& path);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  const GlyphAtlas& atlas(int size_px);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  void* library_ = nullptr;  // FT_Library
  void* face_ = nullptr;     // FT_Face
  std::map<int, std::unique_ptr<GlyphAtlas>> atlases_;
};

}  // namespace hapsim::render
