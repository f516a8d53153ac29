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
#include <stdexcept>
#include <vector>

namespace hapsim::render {
namespace {

// PNG is written by hand around ISA-L's igzip: every row with the "up" filter, deflated at
// level 1. On 1024² demo frames that measured ~2.6x faster than libdeflate level 1 (files ~10%
// larger) and ~4x faster than zlib level 1; the other filters were slower and larger
// (docs/render.md, "Cost").
constexpr uint32_t kPngDeflateLevel = 1;
constexpr uint32_t kPngDeflateLevelBuffer = ISAL_DEF_LVL1_DEFAULT;
constexpr uint8_t kPngFilterUp = 2;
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

// one chunk: length, type, data, CRC-32 of type and data
bool writeChunk(FILE* f, const char type[4], const uint8_t* data, size_t n) {
  uint8_t length[4], crc[4];
  putBigEndian(length, static_cast<uint32_t>(n));
  // PNG's CRC-32 is gzip's (the reflected IEEE polynomial)
  uint32_t c = crc32_gzip_refl(0, reinterpret_cast<const unsigned char*>(type), 4);
  if (n) c = crc32_gzip_refl(c, data, n);
  putBigEndian(crc, c);
  return std::fwrite(length, 1, 4, f) == 4 && std::fwrite(type, 1, 4, f) == 4 &&
         (n == 0 || std::fwrite(data, 1, n, f) == n) && std::fwrite(crc, 1, 4, f) == 4;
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

// `in` as one zlib stream into `out` (grown as needed); returns its size. The level buffer is kept
// per thread: a run's frames are compressed one after another on one thread.
size_t zlibCompress(const std::string& path, const std::vector<uint8_t>& in,
                    std::vector<uint8_t>& out) {
  thread_local std::vector<uint8_t> level_buf(kPngDeflateLevelBuffer);
  if (in.size() > UINT32_MAX) throw std::runtime_error(path + ": image too large for PNG");
  isal_zstream z;
  isal_deflate_init(&z);
  z.level = kPngDeflateLevel;
  z.level_buf = level_buf.data();
  z.level_buf_size = static_cast<uint32_t>(level_buf.size());
  z.gzip_flag = IGZIP_ZLIB;
  z.end_of_stream = 1;
  z.flush = NO_FLUSH;
  z.next_in = const_cast<uint8_t*>(in.data());  // igzip does not write its input
  z.avail_in = static_cast<uint32_t>(in.size());
  // a frame deflates to about 1/7 of its rows; the buffer grows if one does not
  out.resize(std::max<size_t>(out.size(), in.size() / 4 + 1024));
  z.next_out = out.data();
  z.avail_out = static_cast<uint32_t>(std::min<size_t>(out.size(), UINT32_MAX));
  for (;;) {
    if (isal_deflate(&z) != COMP_OK) throw std::runtime_error(path + ": PNG compression failed");
    if (z.internal_state.state == ZSTATE_END) return z.total_out;
    const size_t used = z.total_out;
    out.resize(2 * out.size());
    z.next_out = out.data() + used;
    z.avail_out = static_cast<uint32_t>(std::min<size_t>(out.size() - used, UINT32_MAX));
  }
}

}  // namespace

void writePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3u * static_cast<size_t>(image.width) * image.height)
    throw std::runtime_error(path + ": cannot write an empty or inconsistent image");
  const ClearUpperVectorState on_return;
  // per thread, kept between calls: a run's frames are written one after another on one thread,
  // and fresh megabyte buffers cost page faults each time
  thread_local std::vector<uint8_t> raw, idat;
  // the scanlines, each behind its filter byte: "up" (row 0 against a zero row is the same as
  // none, so it is copied as is)
  const size_t stride = 3u * static_cast<size_t>(image.width);
  raw.resize((stride + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    uint8_t* out = raw.data() + (stride + 1) * y;
    const uint8_t* row = image.rgb.data() + stride * y;
    out[0] = kPngFilterUp;
    if (y == 0) {
      std::memcpy(out + 1, row, stride);
    } else {
      const uint8_t* above = row - stride;
      for (size_t i = 0; i < stride; ++i) out[1 + i] = static_cast<uint8_t>(row[i] - above[i]);
    }
  }
  const size_t idat_size = zlibCompress(path, raw, idat);

  uint8_t ihdr[13] = {};
  putBigEndian(ihdr, static_cast<uint32_t>(image.width));
  putBigEndian(ihdr + 4, static_cast<uint32_t>(image.height));
  ihdr[8] = 8;  // bits per channel
  ihdr[9] = 2;  // colour type: RGB (compression, filter method and interlace stay 0)
  const std::string tmp = path + ".tmp";
  FilePtr f(std::fopen(tmp.c_str(), "wb"));
  if (!f) throw std::runtime_error(tmp + ": cannot open for writing: " + std::strerror(errno));
  const bool ok =
      std::fwrite(kPngSignature, 1, sizeof kPngSignature, f.get()) == sizeof kPngSignature &&
      writeChunk(f.get(), "IHDR", ihdr, sizeof ihdr) &&
      writeChunk(f.get(), "IDAT", idat.data(), idat_size) &&
      writeChunk(f.get(), "IEND", nullptr, 0) && std::fflush(f.get()) == 0 && !std::ferror(f.get());
  if (!ok) {
    const std::string why = std::strerror(errno);
    f.reset();
    std::filesystem::remove(tmp);
    throw std::runtime_error(tmp + ": write failed: " + why);
  }
  f.reset();
  std::filesystem::rename(tmp, path);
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
