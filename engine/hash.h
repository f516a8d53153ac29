#pragma once
// Fnv1a: a small 64-bit FNV-1a hash for determinism checks (final states, trajectories, maps).

#include <cstdint>
#include <cstring>
#include <string>

namespace hapsim {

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

}  // namespace hapsim
