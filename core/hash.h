#pragma once
// 64-bit FNV-1a hashes for determinism checks (final states, trajectories, maps) and cache keys.
// Two variants that give different values: both stay, as stored hashes depend on each.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace hapsim {

/// FNV-1a, byte by byte (the standard algorithm).
class Fnv1a {
 public:
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ull;
    }
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
  uint64_t digest() const { return h_; }
  /// 16 lowercase hex digits.
  std::string hex() const {
    static const char* kDigits = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 0; i < 16; ++i) s[15 - i] = kDigits[(h_ >> (4 * i)) & 0xf];
    return s;
  }

 private:
  uint64_t h_ = 0xcbf29ce484222325ull;
};

/// The default seed of fnv1aWords: not FNV's offset basis (a digit short of it), kept because
/// the renderer's cache keys were made with it.
inline constexpr uint64_t kFnv1aWordsSeed = 1469598103934665603ull;

/// FNV-1a over 8-byte native-endian words, then the tail bytes: not the byte-wise value, but
/// fast enough for a 2048² raster in a few ms. Chain calls by passing the last result as `h`.
inline uint64_t fnv1aWords(const void* data, size_t n, uint64_t h = kFnv1aWordsSeed) {
  constexpr uint64_t kPrime = 1099511628211ull;
  const auto* p = static_cast<const uint8_t*>(data);
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * kPrime;
  }
  for (; i < n; ++i) h = (h ^ p[i]) * kPrime;
  return h;
}

}  // namespace hapsim
