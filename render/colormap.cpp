#include "render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hapsim::render {
namespace {

struct Stop {
  double t;
  Color c;
};

template <size_t N>
Color lookup(const std::array<Stop, N>& stops, double t) {
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0);
  for (size_t i = 1; i < N; ++i) {
    if (t <= stops[i].t) {
      const double f = (t - stops[i - 1].t) / (stops[i].t - stops[i - 1].t);
      const Color& a = stops[i - 1].c;
      const Color& b = stops[i].c;
      auto mix = [f](float x, float y) { return static_cast<float>(x + (y - x) * f); };
      return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), 1.0f};
    }
  }
  return stops[N - 1].c;
}

// hand-picked stops: readable under hillshade, light at the top so peaks stand out
constexpr std::array<Stop, 5> kTerrainStops{{{0.00, {0.18f, 0.42f, 0.22f, 1.0f}},
                                             {0.35, {0.52f, 0.66f, 0.33f, 1.0f}},
                                             {0.65, {0.80f, 0.73f, 0.48f, 1.0f}},
                                             {0.85, {0.62f, 0.47f, 0.32f, 1.0f}},
                                             {1.00, {0.96f, 0.95f, 0.93f, 1.0f}}}};
constexpr std::array<Stop, 5> kTrajectoryStops{{{0.00, {0.10f, 0.05f, 0.55f, 1.0f}},
                                                {0.25, {0.50f, 0.02f, 0.66f, 1.0f}},
                                                {0.50, {0.82f, 0.22f, 0.45f, 1.0f}},
                                                {0.75, {0.98f, 0.55f, 0.20f, 1.0f}},
                                                {1.00, {0.98f, 0.96f, 0.15f, 1.0f}}}};

}  // namespace

Color terrainColor(double t) { return lookup(kTerrainStops, t); }
Color trajectoryColor(double t) { return lookup(kTrajectoryStops, t); }

}  // namespace hapsim::render
