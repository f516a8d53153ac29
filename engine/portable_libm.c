/* The process's libm functions whose glibc versions pick an FMA/AVX2 code path at run time.
 *
 * glibc 2.36 chooses between an SSE2 and an FMA build of sin, cos, exp, log, pow, atan2, ... (and
 * of the functions that call them, such as sinh and tanh) by the CPU, and the two builds differ in
 * the last bit for some arguments (docs/determinism.md). These definitions replace them in every
 * program linked with hapsim::engine: the executable comes first in the dynamic linker's search
 * order, so Bullet's and Embree's calls bind here too. Each forwards to SLEEF's scalar "purec"
 * build (1.0 ULP), plain SSE2 arithmetic with no CPU dispatch, so the answers are the same on
 * every x86-64 CPU. sqrt, fmod, floor and the like are exact in glibc and are left to it. */

#define _GNU_SOURCE
#include <math.h>
#include <sleef.h>

#include "engine/portable_libm.h"

#define HAPSIM_STR2(x) #x
#define HAPSIM_STR(x) HAPSIM_STR2(x)
const char* hapsim_portable_libm(void) {
  return "SLEEF " HAPSIM_STR(SLEEF_VERSION_MAJOR) "." HAPSIM_STR(
      SLEEF_VERSION_MINOR) "." HAPSIM_STR(SLEEF_VERSION_PATCHLEVEL) " purec";
}

/* name(x) for double and name##f(x) for float, 1.0 ULP */
#define HAPSIM_LIBM1(name)                                       \
  double name(double x) { return Sleef_##name##d1_u10purec(x); } \
  float name##f(float x) { return Sleef_##name##f1_u10purec(x); }
#define HAPSIM_LIBM2(name)                                                    \
  double name(double x, double y) { return Sleef_##name##d1_u10purec(x, y); } \
  float name##f(float x, float y) { return Sleef_##name##f1_u10purec(x, y); }

HAPSIM_LIBM1(sin)
HAPSIM_LIBM1(cos)
HAPSIM_LIBM1(tan)
HAPSIM_LIBM1(asin)
HAPSIM_LIBM1(acos)
HAPSIM_LIBM1(atan)
HAPSIM_LIBM2(atan2)
HAPSIM_LIBM1(exp)
HAPSIM_LIBM1(exp2)
HAPSIM_LIBM1(expm1)
HAPSIM_LIBM1(log)
HAPSIM_LIBM1(log2)
HAPSIM_LIBM1(log10)
HAPSIM_LIBM1(log1p)
HAPSIM_LIBM2(pow)
HAPSIM_LIBM1(sinh)
HAPSIM_LIBM1(cosh)
HAPSIM_LIBM1(tanh)
HAPSIM_LIBM1(asinh)
HAPSIM_LIBM1(acosh)
HAPSIM_LIBM1(atanh)

void sincos(double x, double* s, double* c) {
  const Sleef_double_2 r = Sleef_sincosd1_u10purec(x);
  *s = r.x;
  *c = r.y;
}

void sincosf(float x, float* s, float* c) {
  const Sleef_float_2 r = Sleef_sincosf1_u10purec(x);
  *s = r.x;
  *c = r.y;
}
