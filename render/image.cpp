#include "render/image.h"

#include <libdeflate.h>
#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

namespace hapsim::render {
namespace {

// PNG is written by hand around libdeflate (faster than libpng's zlib at the same ratio): every
// row with the "up" filter, deflated at level 1. For a 1024² frame that measured ~1.6x faster
// than zlib level 1 with files ~25% smaller; the other filters and higher levels were slower
// (docs/render.md, "Cost").
constexpr int kPngDeflateLevel = 1;
constexpr uint8_t kPngFilterUp = 2;
constexpr uint8_t kPngSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

struct CompressorFree {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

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
  uint32_t c = libdeflate_crc32(0, type, 4);
  if (n) c = libdeflate_crc32(c, data, n);
  putBigEndian(crc, c);
  return std::fwrite(length, 1, 4, f) == 4 && std::fwrite(type, 1, 4, f) == 4 &&
         (n == 0 || std::fwrite(data, 1, n, f) == n) && std::fwrite(crc, 1, 4, f) == 4;
}

}  // namespace

void writePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3u * static_cast<size_t>(image.width) * image.height)
    throw std::runtime_error(path + ": cannot write an empty or inconsistent image");
  // per thread, kept between calls: a run's frames are written one after another on one thread,
  // and fresh megabyte buffers cost page faults each time
  thread_local std::unique_ptr<libdeflate_compressor, CompressorFree> compressor(
      libdeflate_alloc_compressor(kPngDeflateLevel));
  thread_local std::vector<uint8_t> raw, idat;
  if (!compressor) throw std::runtime_error(path + ": libdeflate out of memory");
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
  idat.resize(libdeflate_zlib_compress_bound(compressor.get(), raw.size()));
  const size_t idat_size =
      libdeflate_zlib_compress(compressor.get(), raw.data(), raw.size(), idat.data(), idat.size());
  if (idat_size == 0) throw std::runtime_error(path + ": PNG compression failed");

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
