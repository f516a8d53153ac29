// Prints one hash of the process's libm answers (sin, cos, exp, pow, atan2, ... and their float
// versions) over 200k arguments each. Linked like hapsim (hapsim::engine), so it gets
// engine/portable_libm.c; libm.sh runs it under glibc hwcaps masks and expects one line. With
// glibc's own functions the masks change it (docs/determinism.md).

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "core/hash.h"
#include "engine/portable_libm.h"

namespace {

uint64_t state = 88172645463325252ull;
// xorshift64: the same arguments on every run, in [0, 1)
double uniform() {
  state ^= state << 13;
  state ^= state >> 7;
  state ^= state << 17;
  return static_cast<double>(state >> 11) * 0x1.0p-53;
}

hapsim::Fnv1a hash;
template <typename T>
void mix(T v) {
  hash.value(v);
}

}  // namespace

int main() {
  for (int i = 0; i < 200000; ++i) {
    const double x = uniform(), y = uniform();
    const double a = 200 * x - 100, s = 2 * x - 1;
    const auto af = static_cast<float>(a), sf = static_cast<float>(s);
    double sc = 0, cc = 0;
    sincos(a, &sc, &cc);
    float sf2 = 0, cf2 = 0;
    sincosf(af, &sf2, &cf2);
    mix(std::sin(a)), mix(std::cos(a)), mix(std::tan(10 * s)), mix(std::asin(s)), mix(std::acos(s));
    mix(std::atan(10 * s)), mix(std::atan2(s, y - 0.5)), mix(std::exp(40 * s)),
        mix(std::log(100 * x));
    mix(std::pow(10 * x, 4 * y - 2)), mix(std::expm1(s)), mix(std::log1p(x)), mix(std::tanh(2 * s));
    mix(std::sinh(2 * s)), mix(std::log2(100 * x)), mix(sc), mix(cc);
    mix(std::sin(af)), mix(std::cos(af)), mix(std::asin(sf)), mix(std::acos(sf));
    mix(std::atan2(sf, static_cast<float>(y - 0.5))), mix(std::exp(20 * sf)),
        mix(std::log(af + 101));
    mix(std::pow(static_cast<float>(10 * x), static_cast<float>(4 * y - 2))), mix(sf2), mix(cf2);
  }
  std::printf("%s %s\n", hash.hex().c_str(), hapsim_portable_libm());
  return 0;
}
