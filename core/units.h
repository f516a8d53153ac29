#pragma once
// Angles: pi and the degree/radian conversions every layer uses. The constants and the functions
// round differently (x * kDegToRad rounds pi / 180 first; degToRad(x) is x * pi / 180), so each
// call site keeps the form it had: results stay bit-identical (trajectory hashes).

namespace hapsim {

inline constexpr double kPi = 3.14159265358979323846;  // the double M_PI is
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

/// deg * pi / 180, in that order.
inline constexpr double degToRad(double deg) { return deg * kPi / 180.0; }
/// rad * 180 / pi, in that order.
inline constexpr double radToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace hapsim
