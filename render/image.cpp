#include "render/image.h"

#include <isa-l/crc.h>
#include <isa-l/igzip_lib.h>
#include <png.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace hapsim::render {
namespace {

// PNG is written by hand around ISA-L's igzip: every row with the "up" filter, deflated at
// level 1 in bands of rows (PngWriter). On 1024² demo frames that measured ~2.6x faster than
// libdeflate level 1 (files ~10% larger) and ~4x faster than zlib level 1; the other filters were
// slower and larger (docs/render.md, "Cost").
constexpr uint32_t kPngDeflateLevel = 1;
constexpr uint32_t kPngDeflateLevelBuffer = ISAL_DEF_LVL1_DEFAULT;
constexpr uint8_t kPngFilterUp = 2;
constexpr int kPngBandRows = PngWriter::kBandRows;
constexpr uint8_t kPngSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

void putBigEndian(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v >> 24);
  p[1] = static_cast<uint8_t>(v >> 16);
  p[2] = static_cast<uint8_t>(v >> 8);
  p[3] = static_cast<uint8_t>(v);
}

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<FILE, FileCloser>;

[[noreturn]] void pngFail(png_structp png, png_const_charp msg) {
  // libpng requires this not to return: jump back to the setjmp in the caller
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  if (what) *what = msg;
  png_longjmp(png, 1);
}
void pngWarn(png_structp, png_const_charp) {}

// one chunk: length, type, data (the pieces one after another), CRC-32 of type and data
bool writeChunk(FILE* f, const char type[4], const std::vector<std::span<const uint8_t>>& data) {
  size_t n = 0;
  for (const auto& piece : data) n += piece.size();
  uint8_t length[4], crc[4];
  putBigEndian(length, static_cast<uint32_t>(n));
  // PNG's CRC-32 is gzip's (the reflected IEEE polynomial)
  uint32_t c = crc32_gzip_refl(0, reinterpret_cast<const unsigned char*>(type), 4);
  for (const auto& piece : data) c = crc32_gzip_refl(c, piece.data(), piece.size());
  putBigEndian(crc, c);
  bool ok = std::fwrite(length, 1, 4, f) == 4 && std::fwrite(type, 1, 4, f) == 4;
  for (const auto& piece : data)
    ok = ok && std::fwrite(piece.data(), 1, piece.size(), f) == piece.size();
  return ok && std::fwrite(crc, 1, 4, f) == 4;
}

// ISA-L's hand-written AVX2/AVX-512 routines (deflate and CRC-32) return with the upper halves of
// the vector registers in use. Until a vzeroupper, SSE code on the same thread runs slow: Bullet's
// vector maths measured 1.6x slower after one call, and a run that wrote its frames on the
// simulation thread took twice as long. Every writePng clears the state on its way out.
#if defined(__x86_64__)
__attribute__((target("avx"))) void zeroUpperAvx() { _mm256_zeroupper(); }
#endif
struct ClearUpperVectorState {
  ~ClearUpperVectorState() {
#if defined(__x86_64__)
    static const bool has_avx = __builtin_cpu_supports("avx");
    if (has_avx) zeroUpperAvx();
#endif
  }
};

// Adler-32 of a byte string A followed by B, from A's and B's and B's length (zlib's
// adler32_combine): s1 = A1 + B1 - 1 and s2 = A2 + B2 + n (A1 - 1), modulo 65521.
uint32_t adlerCombine(uint32_t a, uint32_t b, uint64_t b_length) {
  constexpr uint64_t kMod = 65521;
  const uint64_t n = b_length % kMod;
  const uint64_t a1 = a & 0xffff, a2 = a >> 16, b1 = b & 0xffff, b2 = b >> 16;
  const uint64_t s1 = (a1 + b1 + kMod - 1) % kMod;
  const uint64_t s2 = (a2 + b2 + n * a1 + kMod - n) % kMod;
  return static_cast<uint32_t>(s1 | s2 << 16);
}

// zlib header: deflate with a 32 KB window, no dictionary, check bits (0x7801 % 31 == 0)
constexpr uint8_t kZlibHeader[] = {0x78, 0x01};
// the end of the deflate stream: an empty final stored block
constexpr uint8_t kFinalEmptyBlock[] = {0x01, 0x00, 0x00, 0xff, 0xff};
// what a full flush ends a band with: an empty stored block
constexpr uint8_t kSyncMarker[] = {0x00, 0x00, 0xff, 0xff};

void dropAlphaScalar(const uint8_t* rgba, size_t pixels, uint8_t* rgb) {
  for (size_t i = 0; i < pixels; ++i, rgba += 4, rgb += 3) {
    rgb[0] = rgba[0];
    rgb[1] = rgba[1];
    rgb[2] = rgba[2];
  }
}

#if defined(__x86_64__)
// four pixels' 12 colour bytes at the bottom of a register, zeros above
__attribute__((target("ssse3"))) inline __m128i colourBytes(const uint8_t* rgba) {
  const __m128i keep = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
  return _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rgba)), keep);
}

// 16 pixels a step: four loads of 12 colour bytes each make three 16-byte stores
__attribute__((target("ssse3"))) void dropAlphaSsse3(const uint8_t* rgba, size_t pixels,
                                                     uint8_t* rgb) {
  size_t i = 0;
  for (; i + 16 <= pixels; i += 16) {
    const uint8_t* in = rgba + 4 * i;
    uint8_t* out = rgb + 3 * i;
    const __m128i a = colourBytes(in), b = colourBytes(in + 16), c = colourBytes(in + 32),
                  d = colourBytes(in + 48);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_or_si128(a, _mm_slli_si128(b, 12)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 16),
                     _mm_or_si128(_mm_srli_si128(b, 4), _mm_slli_si128(c, 8)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 32),
                     _mm_or_si128(_mm_srli_si128(c, 8), _mm_slli_si128(d, 4)));
  }
  dropAlphaScalar(rgba + 4 * i, pixels - i, rgb + 3 * i);
}
#endif

}  // namespace

void dropAlpha(const uint8_t* rgba, size_t pixels, uint8_t* rgb) {
#if defined(__x86_64__)
  static const bool has_ssse3 = __builtin_cpu_supports("ssse3");
  if (has_ssse3) return dropAlphaSsse3(rgba, pixels, rgb);
#endif
  dropAlphaScalar(rgba, pixels, rgb);
}

struct PngWriter::State {
  struct Band {
    std::vector<uint8_t> deflated;  // raw deflate blocks, byte-aligned, ending in kSyncMarker
    size_t deflated_size = 0;
    uint32_t adler = 1;   // Adler-32 of the band's filtered rows
    size_t raw_size = 0;  // bytes of those rows
  };
  int width = 0, height = 0;
  std::vector<uint8_t> previous;  // the last image's pixels
  std::vector<Band> bands;
  std::vector<uint8_t> raw;  // one band's filtered rows
  std::vector<uint8_t> level_buf = std::vector<uint8_t>(kPngDeflateLevelBuffer);
  int compressed = 0;

  void deflateBand(const std::string& path, Band& band);
};

// The filtered rows in `raw` as deflate blocks that start with no history and end byte-aligned
// (a full flush), so bands can be joined in any mix of old and new.
void PngWriter::State::deflateBand(const std::string& path, Band& band) {
  isal_zstream z;
  isal_deflate_init(&z);
  z.level = kPngDeflateLevel;
  z.level_buf = level_buf.data();
  z.level_buf_size = static_cast<uint32_t>(level_buf.size());
  z.gzip_flag = IGZIP_DEFLATE;
  z.end_of_stream = 0;
  z.flush = FULL_FLUSH;
  z.next_in = raw.data();
  z.avail_in = static_cast<uint32_t>(raw.size());
  // rows deflate to about 1/7; the buffer grows when they do not
  band.deflated.resize(std::max(band.deflated.size(), raw.size() / 4 + 1024));
  z.next_out = band.deflated.data();
  z.avail_out = static_cast<uint32_t>(band.deflated.size());
  for (;;) {
    if (isal_deflate(&z) != COMP_OK) throw std::runtime_error(path + ": PNG compression failed");
    if (z.avail_in == 0 && z.avail_out > 0) break;
    const size_t used = z.total_out;
    band.deflated.resize(2 * band.deflated.size());
    z.next_out = band.deflated.data() + used;
    z.avail_out = static_cast<uint32_t>(band.deflated.size() - used);
  }
  band.deflated_size = z.total_out;
  if (band.deflated_size < sizeof kSyncMarker ||
      std::memcmp(band.deflated.data() + band.deflated_size - sizeof kSyncMarker, kSyncMarker,
                  sizeof kSyncMarker) != 0)
    throw std::runtime_error(path + ": PNG compression did not end a band on a full flush");
  band.adler = isal_adler32(1, raw.data(), raw.size());
  band.raw_size = raw.size();
}

PngWriter::PngWriter() : s_(std::make_unique<State>()) {}
PngWriter::~PngWriter() = default;
void PngWriter::reset() { s_->previous.clear(); }
int PngWriter::bandsCompressed() const { return s_->compressed; }
int PngWriter::bands() const { return static_cast<int>(s_->bands.size()); }

void PngWriter::write(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3u * static_cast<size_t>(image.width) * image.height)
    throw std::runtime_error(path + ": cannot write an empty or inconsistent image");
  if (image.rgb.size() / image.height + 1 > UINT32_MAX / kPngBandRows)
    throw std::runtime_error(path + ": image too wide for PNG");
  const ClearUpperVectorState on_return;
  State& st = *s_;
  const size_t stride = 3u * static_cast<size_t>(image.width);
  const int band_count = (image.height + kPngBandRows - 1) / kPngBandRows;
  const bool same_size = st.width == image.width && st.height == image.height &&
                         st.previous.size() == image.rgb.size();
  // the bands to compress: all but those whose rows, and the row above (the "up" filter reads
  // it), are the previous image's
  std::vector<uint8_t> changed(band_count, 1);
  if (same_size)
    for (int b = 0; b < band_count; ++b) {
      const int y0 = b * kPngBandRows, y1 = std::min(image.height, y0 + kPngBandRows);
      const size_t from = stride * std::max(0, y0 - 1), to = stride * y1;
      changed[b] = std::memcmp(st.previous.data() + from, image.rgb.data() + from, to - from) != 0;
    }
  // until every band is this image's, nothing is kept: a write that fails half-way leaves a
  // writer that compresses all bands next time
  std::vector<uint8_t> previous = std::move(st.previous);
  st.previous.clear();
  st.bands.resize(band_count);
  st.width = image.width, st.height = image.height;
  st.compressed = 0;
  for (int b = 0; b < band_count; ++b) {
    if (!changed[b]) continue;
    const int y0 = b * kPngBandRows, y1 = std::min(image.height, y0 + kPngBandRows);
    // the band's scanlines, each behind its filter byte: "up" (row 0 against a zero row is the
    // same as none, so it is copied as is)
    st.raw.resize((stride + 1) * (y1 - y0));
    for (int y = y0; y < y1; ++y) {
      uint8_t* out = st.raw.data() + (stride + 1) * (y - y0);
      const uint8_t* row = image.rgb.data() + stride * y;
      out[0] = kPngFilterUp;
      if (y == 0) {
        std::memcpy(out + 1, row, stride);
      } else {
        const uint8_t* above = row - stride;
        for (size_t i = 0; i < stride; ++i) out[1 + i] = static_cast<uint8_t>(row[i] - above[i]);
      }
    }
    st.deflateBand(path, st.bands[b]);
    ++st.compressed;
    // the last image takes this band's rows; the kept bands' rows are the same already
    if (same_size)
      std::memcpy(previous.data() + stride * y0, image.rgb.data() + stride * y0,
                  stride * (y1 - y0));
  }
  if (same_size)
    st.previous = std::move(previous);
  else
    st.previous = image.rgb;

  // IDAT: the zlib header, the bands, the final block, the Adler-32 of all rows
  uint32_t adler = 1;
  for (const State::Band& band : st.bands) adler = adlerCombine(adler, band.adler, band.raw_size);
  uint8_t trailer[4];
  putBigEndian(trailer, adler);
  std::vector<std::span<const uint8_t>> idat = {kZlibHeader};
  for (const State::Band& band : st.bands)
    idat.emplace_back(band.deflated.data(), band.deflated_size);
  idat.emplace_back(kFinalEmptyBlock);
  idat.emplace_back(trailer);
  size_t idat_size = 0;
  for (const auto& piece : idat) idat_size += piece.size();
  if (idat_size > 0x7fffffffu) throw std::runtime_error(path + ": image too large for PNG");

  uint8_t ihdr[13] = {};
  putBigEndian(ihdr, static_cast<uint32_t>(image.width));
  putBigEndian(ihdr + 4, static_cast<uint32_t>(image.height));
  ihdr[8] = 8;  // bits per channel
  ihdr[9] = 2;  // colour type: RGB (compression, filter method and interlace stay 0)
  const std::string tmp = path + ".tmp";
  FilePtr f(std::fopen(tmp.c_str(), "wb"));
  if (!f) throw std::system_error(errno, std::generic_category(), "cannot write " + path);
  const bool ok =
      std::fwrite(kPngSignature, 1, sizeof kPngSignature, f.get()) == sizeof kPngSignature &&
      writeChunk(f.get(), "IHDR", {ihdr}) && writeChunk(f.get(), "IDAT", idat) &&
      writeChunk(f.get(), "IEND", {}) && std::fflush(f.get()) == 0 && !std::ferror(f.get());
  if (!ok) {
    const int err = errno;
    f.reset();
    std::filesystem::remove(tmp);
    throw std::system_error(err, std::generic_category(), "cannot write " + path);
  }
  f.reset();
  std::filesystem::rename(tmp, path);
}

void writePng(const std::string& path, const Image& image) {
  // per thread, kept between calls: a run's frames are written one after another on one thread,
  // so unchanged bands are not compressed again, and fresh megabyte buffers cost page faults
  thread_local PngWriter writer;
  writer.write(path, image);
}

Image readPng(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"));
  if (!f) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  png_byte sig[8] = {};
  if (std::fread(sig, 1, sizeof sig, f.get()) != sizeof sig || png_sig_cmp(sig, 0, sizeof sig) != 0)
    throw std::runtime_error(path + ": not a PNG file");
  std::string error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, pngFail, pngWarn);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error(path + ": libpng out of memory");
  }
  Image img;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(path + ": PNG read failed: " + error);
  }
  png_init_io(png, f.get());
  png_set_sig_bytes(png, sizeof sig);
  png_read_info(png, info);
  // expand everything to 8-bit RGB
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_strip_alpha(png);
  png_set_gray_to_rgb(png);
  png_read_update_info(png, info);
  img.width = static_cast<int>(png_get_image_width(png, info));
  img.height = static_cast<int>(png_get_image_height(png, info));
  img.rgb.resize(3u * static_cast<size_t>(img.width) * img.height);
  rows.resize(img.height);
  for (int y = 0; y < img.height; ++y)
    rows[y] = img.rgb.data() + 3u * static_cast<size_t>(y) * img.width;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

}  // namespace hapsim::render
