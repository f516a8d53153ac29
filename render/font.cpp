#include "render/font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace hapsim::render {
namespace {

constexpr const char* kDejaVuSans = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr int kFirstChar = 32, kLastChar = 126;
constexpr int kAtlasWidth = 512;  // px; rows grow as needed
constexpr int kGlyphPadding = 1;  // px between glyphs so bilinear sampling never bleeds

}  // namespace

const Glyph& GlyphAtlas::glyph(char c) const {
  const int i = static_cast<unsigned char>(c);
  return glyphs[(i >= kFirstChar && i <= kLastChar ? i : '?') - kFirstChar];
}

int GlyphAtlas::textWidth(const std::string& text) const {
  int w = 0;
  for (char c : text) w += glyph(c).advance;
  return w;
}

std::string Font::findDefault() {
  if (const char* env = std::getenv("HAPSIM_FONT"); env && *env && std::filesystem::exists(env))
    return env;
  if (std::filesystem::exists(kDejaVuSans)) return kDejaVuSans;
  return "";
}

Font::Font(const std::string& path) : path_(path) {
  FT_Library lib = nullptr;
  if (FT_Init_FreeType(&lib) != 0)
    throw std::runtime_error("render: FreeType failed to initialize");
  library_ = lib;
  FT_Face face = nullptr;
  if (FT_New_Face(lib, path.c_str(), 0, &face) != 0) {
    FT_Done_FreeType(lib);
    library_ = nullptr;
    throw std::runtime_error(path + ": FreeType cannot read this font");
  }
  face_ = face;
}

Font::~Font() {
  if (face_) FT_Done_Face(static_cast<FT_Face>(face_));
  if (library_) FT_Done_FreeType(static_cast<FT_Library>(library_));
}

const GlyphAtlas& Font::atlas(int size_px) {
  size_px = std::max(size_px, 4);
  auto it = atlases_.find(size_px);
  if (it != atlases_.end()) return *it->second;
  auto face = static_cast<FT_Face>(face_);
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size_px));
  auto a = std::make_unique<GlyphAtlas>();
  a->size_px = size_px;
  a->width = kAtlasWidth;
  a->ascender = static_cast<int>(face->size->metrics.ascender >> 6);
  a->descender = static_cast<int>(face->size->metrics.descender >> 6);
  // shelf packing: left to right, a new row when the current one is full
  int pen_x = kGlyphPadding, pen_y = kGlyphPadding, row_h = 0;
  std::vector<std::vector<uint8_t>> bitmaps(kLastChar - kFirstChar + 1);
  for (int c = kFirstChar; c <= kLastChar; ++c) {
    Glyph& g = a->glyphs[c - kFirstChar];
    if (FT_Load_Char(face, static_cast<FT_ULong>(c), FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot s = face->glyph;
    g.w = static_cast<int>(s->bitmap.width);
    g.h = static_cast<int>(s->bitmap.rows);
    g.left = s->bitmap_left;
    g.top = s->bitmap_top;
    g.advance = static_cast<int>(s->advance.x >> 6);
    if (pen_x + g.w + kGlyphPadding > kAtlasWidth) {
      pen_x = kGlyphPadding;
      pen_y += row_h + kGlyphPadding;
      row_h = 0;
    }
    g.x = pen_x;
    g.y = pen_y;
    pen_x += g.w + kGlyphPadding;
    row_h = std::max(row_h, g.h);
    auto& bm = bitmaps[c - kFirstChar];
    bm.resize(static_cast<size_t>(g.w) * g.h);
    for (int y = 0; y < g.h; ++y)
      for (int x = 0; x < g.w; ++x)
        bm[static_cast<size_t>(y) * g.w + x] = s->bitmap.buffer[y * s->bitmap.pitch + x];
  }
  a->height = pen_y + row_h + kGlyphPadding;
  a->alpha.assign(static_cast<size_t>(a->width) * a->height, 0);
  for (int c = kFirstChar; c <= kLastChar; ++c) {
    const Glyph& g = a->glyphs[c - kFirstChar];
    const auto& bm = bitmaps[c - kFirstChar];
    for (int y = 0; y < g.h; ++y)
      std::copy_n(bm.data() + static_cast<size_t>(y) * g.w, g.w,
                  a->alpha.data() + static_cast<size_t>(g.y + y) * a->width + g.x);
  }
  return *(atlases_[size_px] = std::move(a));
}

}  // namespace hapsim::render
