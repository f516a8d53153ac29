#include "engine/terrain_gen.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

#include "core/input_error.h"
#include "core/units.h"
#include "engine/terrain_io.h"
#include "engine/terrain_shape.h"
#include "engine/text.h"

namespace hapsim::engine {
namespace {

// the paper's scenario sizes (m)
constexpr double kHillsWidth = 32.32, kHillsLength = 32.47;
constexpr double kHillsZMin = 0.549, kHillsZMax = 2.973;
constexpr double kForestWidth = 43.76, kForestLength = 43.79;
constexpr double kForestZMin = 0.582, kForestZMax = 1.426;

// one octave of value noise: wavelength (m) and relative amplitude
struct Octave {
  double wavelength, amplitude;
};
// hills: a few big hills with smaller ones on their flanks
constexpr Octave kHillsOctaves[] = {{8.0, 1.0}, {4.0, 0.4}, {2.0, 0.1}};
// forest: gently rolling ground
constexpr Octave kForestOctaves[] = {{18.0, 1.0}, {8.0, 0.35}, {3.0, 0.06}};

// forest obstacles
constexpr int kTrees = 90, kRocks = 45;
constexpr int kPlacementTries = 200;    // per obstacle before giving up on it
constexpr double kObstacleGap = 1.2;    // free space between obstacle footprints (m)
constexpr double kKeepOutRadius = 3.0;  // clear discs for starts and goals (m)
constexpr double kKeepOutInset = 3.0;   // corner discs sit this far inside each corner (m)
constexpr double kBorder = 1.0;         // obstacles stay this far from the edge (m)
constexpr double kTrunkRadiusMin = 0.15, kTrunkRadiusMax = 0.30;  // at the base (m)
constexpr double kTrunkTaper = 0.6;                               // top radius / base radius
constexpr double kTreeHeightMin = 3.0, kTreeHeightMax = 6.0;      // (m)
constexpr int kTrunkSides = 10;
constexpr double kRockRadiusMin = 0.25, kRockRadiusMax = 0.70;  // base semi-axes (m)
constexpr double kRockHeightMin = 0.15, kRockHeightMax = 0.45;  // above ground (m)
constexpr double kRockTopMin = 0.35, kRockTopMax = 0.65;        // top ring / base ring
constexpr int kRockSides = 7;
constexpr double kSink = 0.05;  // obstacle bases sit this far below the lowest ground under them

// default grid spacing (m)
constexpr double kDefaultResolution = 0.1, kForestResolution = 0.125;

// ramp
constexpr double kRampApproach = 5.0, kRampTop = 5.0;  // flat before and after the incline (m)

// pits, terrace, knife_ridge, boulders
constexpr double kHazardSize = 30.0;  // default side of the square (m)
constexpr double kSmallSize = 10.0;   // flat, tilt_table default side (m)
constexpr double kMaxSize = 2000.0;   // largest side or length of anything (m)
constexpr int kMaxCount = 100000;
constexpr int kMaxSteps = 100000;
// rolling tops (pits, boulders): value noise with ~8 m hills and a little 4 m detail
constexpr Octave kRollingOctaves[] = {{8.0, 1.0}, {4.0, 0.25}};
// a sample within this of a feature's boundary line counts as on it (m): float rounding of
// origin + i * spacing
constexpr double kOnLine = 1e-9;
constexpr double kPitRampWidth = 2.0;  // each pit's ramp (m)
// knife_ridge pass: its rise is k height / tan(angle) long, k = this. Over it the ridge R (at most
// height) is scaled by s(t) = 3t^2 - 2t^3, so the gradient is at most
// tan(angle) max_t sqrt(s^2 + (6t(1 - t) / k)^2): exactly tan(angle) (at t = 1) for k >= 2.45,
// while 1.5 would give 1.16 tan(angle) at the crest
constexpr double kPassTransition = 2.5;
constexpr double kBoulderGap = 0.2;       // least free space between boulder footprints (m)
constexpr int kMaxBucketsPerSide = 1024;  // boulder placement's neighbour grid

// splitmix64: a tiny seeded generator whose output is the same everywhere
struct SplitMix {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

// value noise in [0, 1): random values on an integer lattice, quintic-smoothed between
class ValueNoise {
 public:
  explicit ValueNoise(uint64_t seed) : seed_(seed) {}
  double operator()(double x, double y) const {
    const double fx = std::floor(x), fy = std::floor(y);
    const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
    const double u = fade(x - fx), v = fade(y - fy);
    const double a = lattice(ix, iy), b = lattice(ix + 1, iy);
    const double c = lattice(ix, iy + 1), d = lattice(ix + 1, iy + 1);
    return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
  }

 private:
  static double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
  double lattice(int64_t ix, int64_t iy) const {
    SplitMix h{seed_ ^ (static_cast<uint64_t>(ix) * 0x9e3779b97f4a7c15ull) ^
               (static_cast<uint64_t>(iy) * 0xc2b2ae3d27d4eb4full)};
    return h.uniform();
  }
  uint64_t seed_;
};

// a grid of n cells over `extent` with spacing close to `res`, centred on 0
struct Axis {
  int samples;
  double spacing, start;
};
Axis axis(double extent, double res) {
  const int cells = std::max(1, static_cast<int>(std::lround(extent / res)));
  return {cells + 1, extent / cells, -0.5 * extent};
}

template <class F>
HeightGrid sampleGrid(const Axis& ax, const Axis& ay, F&& height) {
  HeightGrid g;
  g.nx = ax.samples;
  g.ny = ay.samples;
  g.dx = ax.spacing;
  g.dy = ay.spacing;
  g.origin = {ax.start, ay.start};
  g.z.resize(static_cast<size_t>(g.nx) * g.ny);
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      g.z[static_cast<size_t>(iy) * g.nx + ix] =
          static_cast<float>(height(g.origin.x() + ix * g.dx, g.origin.y() + iy * g.dy));
  return g;
}

// fractal value noise rescaled so its minimum and maximum are exactly zmin and zmax
template <size_t N>
HeightGrid noiseGrid(double width, double length, double res, const Octave (&octaves)[N],
                     uint64_t seed, double zmin, double zmax) {
  std::vector<ValueNoise> layers;
  SplitMix seeds{seed};
  for (size_t k = 0; k < N; ++k) layers.emplace_back(seeds.next());
  const Axis ax = axis(width, res), ay = axis(length, res);
  auto raw_height = [&](double x, double y) {
    double h = 0;
    for (size_t k = 0; k < N; ++k)
      h += octaves[k].amplitude * layers[k](x / octaves[k].wavelength, y / octaves[k].wavelength);
    return h;
  };
  std::vector<double> raw;
  raw.reserve(static_cast<size_t>(ax.samples) * ay.samples);
  for (int iy = 0; iy < ay.samples; ++iy)
    for (int ix = 0; ix < ax.samples; ++ix)
      raw.push_back(raw_height(ax.start + ix * ax.spacing, ay.start + iy * ay.spacing));
  HeightGrid g = sampleGrid(ax, ay, [](double, double) { return 0.0; });
  const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
  const double scale = (zmax - zmin) / (*hi - *lo);
  for (size_t i = 0; i < raw.size(); ++i)
    g.z[i] = static_cast<float>(zmin + (raw[i] - *lo) * scale);
  return g;
}

// lowest ground height over a disc (sampled at the centre and on its rim)
double lowestGround(const Terrain& g, double x, double y, double r) {
  constexpr int kRimSamples = 16;
  double lo = groundHeight(g, x, y);
  for (int k = 0; k < kRimSamples; ++k) {
    const double a = 2 * M_PI * k / kRimSamples;
    lo = std::min(lo, groundHeight(g, x + r * std::cos(a), y + r * std::sin(a)));
  }
  return lo;
}

// a closed convex frustum between two elliptical rings (z0 below z1), `sides` vertices per ring
TriangleMesh frustum(int sides, double a0, double b0, double z0, double a1, double b1, double z1) {
  TriangleMesh m;
  for (int ring = 0; ring < 2; ++ring)
    for (int k = 0; k < sides; ++k) {
      const double ang = 2 * M_PI * k / sides;
      const double a = ring ? a1 : a0, b = ring ? b1 : b0;
      m.vertices.emplace_back(static_cast<float>(a * std::cos(ang)),
                              static_cast<float>(b * std::sin(ang)),
                              static_cast<float>(ring ? z1 : z0));
    }
  const auto n = static_cast<uint32_t>(sides);
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t k1 = (k + 1) % n;
    m.triangles.push_back({k, k1, n + k1});  // sides, outward
    m.triangles.push_back({k, n + k1, n + k});
  }
  for (uint32_t k = 1; k + 1 < n; ++k) {
    m.triangles.push_back({0, k + 1, k});          // bottom, facing down
    m.triangles.push_back({n, n + k, n + k + 1});  // top, facing up
  }
  return m;
}

struct Disc {
  double x, y, r;
};

void addForestObstacles(Terrain& t, SplitMix& rng) {
  const Terrain& g = t;
  const double hx = 0.5 * kForestWidth - kBorder, hy = 0.5 * kForestLength - kBorder;
  const double cx = 0.5 * kForestWidth - kKeepOutInset, cy = 0.5 * kForestLength - kKeepOutInset;
  std::vector<Disc> taken = {{0, 0, kKeepOutRadius},
                             {cx, cy, kKeepOutRadius},
                             {-cx, cy, kKeepOutRadius},
                             {cx, -cy, kKeepOutRadius},
                             {-cx, -cy, kKeepOutRadius}};
  auto place = [&](double r, double& x, double& y) {
    for (int k = 0; k < kPlacementTries; ++k) {
      x = rng.uniform(-hx + r, hx - r);
      y = rng.uniform(-hy + r, hy - r);
      bool free = true;
      for (const auto& d : taken)
        if (std::hypot(x - d.x, y - d.y) < r + d.r + kObstacleGap) free = false;
      if (free) {
        taken.push_back({x, y, r});
        return true;
      }
    }
    return false;
  };
  auto add = [&](const std::string& name, TriangleMesh mesh, double x, double y, double yaw) {
    Obstacle ob;
    ob.name = name;
    ob.mesh = std::move(mesh);
    ob.pose.translation() = Eigen::Vector3d(x, y, groundHeight(g, x, y));
    ob.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.obstacles.push_back(std::move(ob));
  };
  char name[32];
  for (int i = 0; i < kTrees; ++i) {
    const double r = rng.uniform(kTrunkRadiusMin, kTrunkRadiusMax);
    const double h = rng.uniform(kTreeHeightMin, kTreeHeightMax);
    double x, y;
    if (!place(r, x, y)) continue;
    const double base = lowestGround(g, x, y, r) - kSink - groundHeight(g, x, y);
    std::snprintf(name, sizeof name, "tree_%03d", i);
    add(name, frustum(kTrunkSides, r, r, base, kTrunkTaper * r, kTrunkTaper * r, h), x, y, 0.0);
  }
  for (int i = 0; i < kRocks; ++i) {
    const double a = rng.uniform(kRockRadiusMin, kRockRadiusMax);
    const double b = rng.uniform(kRockRadiusMin, kRockRadiusMax);
    const double h = rng.uniform(kRockHeightMin, kRockHeightMax);
    const double top = rng.uniform(kRockTopMin, kRockTopMax);
    const double yaw = rng.uniform(0, 2 * M_PI);
    double x, y;
    if (!place(std::max(a, b), x, y)) continue;
    const double base = lowestGround(g, x, y, std::max(a, b)) - kSink - groundHeight(g, x, y);
    std::snprintf(name, sizeof name, "rock_%03d", i);
    add(name, frustum(kRockSides, a, b, base, top * a, top * b, h), x, y, yaw);
  }
}

// fractal value noise, unscaled: the sum of the octaves' layers
class FractalNoise {
 public:
  FractalNoise(const Octave* octaves, size_t n, uint64_t seed) : octaves_(octaves, octaves + n) {
    SplitMix seeds{seed};
    for (size_t k = 0; k < n; ++k) layers_.emplace_back(seeds.next());
  }
  double operator()(double x, double y) const {
    double h = 0;
    for (size_t k = 0; k < octaves_.size(); ++k)
      h += octaves_[k].amplitude *
           layers_[k](x / octaves_[k].wavelength, y / octaves_[k].wavelength);
    return h;
  }

 private:
  std::vector<Octave> octaves_;
  std::vector<ValueNoise> layers_;
};

// the top of pits and boulders: 0 everywhere for amplitude 0, else rolling hills rescaled so the
// grid's samples span exactly [0, amplitude]; callable anywhere (the pit ramps join it between
// samples)
class RollingTop {
 public:
  RollingTop(double amplitude, uint64_t seed, const Axis& ax, const Axis& ay)
      : noise_(kRollingOctaves, std::size(kRollingOctaves), seed) {
    if (!(amplitude > 0)) return;
    double lo = INFINITY, hi = -INFINITY;
    for (int iy = 0; iy < ay.samples; ++iy)
      for (int ix = 0; ix < ax.samples; ++ix) {
        const double h = noise_(ax.start + ix * ax.spacing, ay.start + iy * ay.spacing);
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
    lo_ = lo;
    scale_ = hi > lo ? amplitude / (hi - lo) : 0.0;
  }
  double operator()(double x, double y) const {
    return scale_ == 0 ? 0.0 : (noise_(x, y) - lo_) * scale_;
  }

 private:
  FractalNoise noise_;
  double lo_ = 0, scale_ = 0;
};

// like axis(), with an even number of cells so the centre line (0) is a sample line
Axis evenAxis(double extent, double res) {
  const int cells = 2 * std::max(1, static_cast<int>(std::lround(extent / (2 * res))));
  return {cells + 1, extent / cells, -0.5 * extent};
}

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

bool isSquareHazard(const std::string& kind) {
  return kind == "pits" || kind == "terrace" || kind == "knife_ridge" || kind == "boulders";
}

// the unset optionals' per-kind defaults
double sizeOf(const TerrainGenOptions& o) {
  return o.size.value_or(isSquareHazard(o.kind) ? kHazardSize : kSmallSize);
}
double angleOf(const TerrainGenOptions& o) {
  return o.angle_deg.value_or(o.kind == "knife_ridge" ? 50.0 : 20.0);
}
int countOf(const TerrainGenOptions& o) { return o.count.value_or(o.kind == "boulders" ? 60 : 1); }
double resolutionOf(const TerrainGenOptions& o) {
  return o.resolution.value_or(o.kind == "forest" ? kForestResolution : kDefaultResolution);
}
double tanDeg(double deg) { return std::tan(degToRad(deg)); }

// grid samples the kind will allocate (double: no overflow before the limit is checked)
double gridSamples(const TerrainGenOptions& o) {
  const double res = resolutionOf(o);
  auto samples = [](double extent, double r) { return std::max(1.0, std::round(extent / r)) + 1; };
  if (o.kind == "hills") return samples(kHillsWidth, res) * samples(kHillsLength, res);
  if (o.kind == "forest") return samples(kForestWidth, res) * samples(kForestLength, res);
  if (o.kind == "ramp")
    return samples(o.length + kRampApproach + kRampTop, res) * samples(o.width, res);
  return samples(sizeOf(o), res) * samples(sizeOf(o), res);
}

// collects the first failed check
struct Checks {
  std::optional<TerrainGenProblem> first;
  void require(bool ok, const std::string& field, double value, const std::string& expected) {
    if (!ok && !first) first = TerrainGenProblem{field, value, expected};
  }
  // value in [lo, hi] (open ends when lo_open / hi_open), finite
  void range(const std::string& field, double v, double lo, bool lo_open, double hi, bool hi_open,
             const std::string& unit) {
    const bool ok =
        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    require(ok, field, v,
            std::string("a number in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
                (hi_open ? ")" : "]") + (unit.empty() ? "" : " " + unit));
  }
  // an integer field in [lo, hi]
  void count(const std::string& field, int v, int lo, int hi) {
    require(v >= lo && v <= hi, field, v,
            "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
};

// boulders: (x, y) centre, footprint radius, height above the top
struct Boulder {
  double x, y, r, h;
};

// rejection sampling: footprints inside the square, kBoulderGap apart, clear of the start/goal
// discs; throws when one does not fit in kPlacementTries draws
std::vector<Boulder> placeBoulders(const TerrainGenOptions& o, double size, int count,
                                   SplitMix& rng) {
  const double half = 0.5 * size, inset = half - kKeepOutInset;
  const Disc keep[] = {{0, 0, kKeepOutRadius},
                       {inset, inset, kKeepOutRadius},
                       {-inset, inset, kKeepOutRadius},
                       {inset, -inset, kKeepOutRadius},
                       {-inset, -inset, kKeepOutRadius}};
  // buckets at least as wide as the farthest two centres can be and still clash, so a new
  // boulder need only look at the 3 x 3 buckets around its own
  const double cell = std::max(2 * o.radius_max + kBoulderGap, size / kMaxBucketsPerSide);
  const int side = std::max(1, static_cast<int>(std::ceil(size / cell)));
  std::vector<std::vector<int>> buckets(static_cast<size_t>(side) * side);
  auto bucket = [&](double v) {
    return std::clamp(static_cast<int>(std::floor((v + half) / cell)), 0, side - 1);
  };
  std::vector<Boulder> placed;
  for (int i = 0; i < count; ++i) {
    const double r = rng.uniform(o.radius_min, o.radius_max);
    const double h = rng.uniform(o.height_min, o.height_max);
    bool ok = false;
    for (int k = 0; k < kPlacementTries && !ok; ++k) {
      const double x = rng.uniform(-half + r, half - r), y = rng.uniform(-half + r, half - r);
      ok = true;
      for (const Disc& d : keep) ok = ok && std::hypot(x - d.x, y - d.y) >= r + d.r;
      const int bx = bucket(x), by = bucket(y);
      for (int jy = std::max(0, by - 1); ok && jy <= std::min(side - 1, by + 1); ++jy)
        for (int jx = std::max(0, bx - 1); ok && jx <= std::min(side - 1, bx + 1); ++jx)
          for (int j : buckets[static_cast<size_t>(jy) * side + jx]) {
            const Boulder& b = placed[static_cast<size_t>(j)];
            if (std::hypot(x - b.x, y - b.y) < r + b.r + kBoulderGap) {
              ok = false;
              break;
            }
          }
      if (ok) {
        buckets[static_cast<size_t>(by) * side + bx].push_back(static_cast<int>(placed.size()));
        placed.push_back({x, y, r, h});
      }
    }
    if (!ok) {
      std::ostringstream os;
      os << "terrain gen: count = " << count << "; only " << i << " boulders fit (each drawn "
         << kPlacementTries << " times, " << kBoulderGap
         << " m apart, clear of the 3 m discs); expected fewer boulders, a larger size or "
            "smaller radius_max";
      throw InputError(os.str());
    }
  }
  return placed;
}

HeightGrid pitsGrid(const TerrainGenOptions& o, uint64_t seed) {
  const double size = sizeOf(o), res = resolutionOf(o);
  const Axis a = axis(size, res);
  const RollingTop top(o.amplitude, seed, a, a);
  const int n = countOf(o);
  const double spacing = size / n, half = 0.5 * o.pit_size, ramp = tanDeg(o.ramp_deg);
  // the centre of the pit row or column whose cell holds v
  auto centre = [&](double v) {
    const int i = std::clamp(static_cast<int>(std::floor((v + 0.5 * size) / spacing)), 0, n - 1);
    return -0.5 * size + spacing * (i + 0.5);
  };
  return sampleGrid(a, a, [&](double x, double y) {
    const double cx = centre(x), cy = centre(y);
    if (std::abs(x - cx) > half + kOnLine || std::abs(y - cy) > half + kOnLine) return top(x, y);
    double z = -o.depth;
    if (o.ramp_deg > 0 && x - (cx - half) <= kPitRampWidth + kOnLine) {
      // the ramp along the west wall: leaves the south rim heading +y and descends to the floor
      const double y0 = cy - half;
      z = std::max(z, top(x, y0) - std::max(0.0, y - y0) * ramp);
    }
    return z;
  });
}

HeightGrid terraceGrid(const TerrainGenOptions& o) {
  const double size = sizeOf(o), res = resolutionOf(o);
  const Axis a = axis(size, res);
  const int s = o.steps;
  const double w = size / (2 * s + 1), strip = 0.5 * size - o.ramp_width;
  return sampleGrid(a, a, [&](double x, double y) {
    if (o.ramp_width > 0 && y >= strip - kOnLine)
      return o.step_height * std::max(0.0, s - std::abs(x) / w);  // through the flats' centres
    // flats counted down from the plateau (|x| <= w / 2); a sample on a step line is upper flat's
    const int down =
        std::clamp(static_cast<int>(std::ceil((std::abs(x) - 0.5 * w) / w - kOnLine / w)), 0, s);
    return o.step_height * (s - down);
  });
}

HeightGrid knifeRidgeGrid(const TerrainGenOptions& o) {
  const double size = sizeOf(o), res = resolutionOf(o);
  const Axis a = evenAxis(size, res);
  const double flank = tanDeg(angleOf(o));
  // the pass: the ridge scaled by a smoothstep in |y|, no kink anywhere and no steeper than the
  // flanks (kPassTransition)
  const double rise = kPassTransition * o.height / flank;
  return sampleGrid(a, a, [&](double x, double y) {
    const double ridge =
        std::clamp(o.height - (std::abs(x) - 0.5 * o.crest_width) * flank, 0.0, o.height);
    if (!(o.pass_width > 0)) return ridge;
    return ridge * smoothstep((std::abs(y) - 0.5 * o.pass_width - kOnLine) / rise);
  });
}

HeightGrid bouldersGrid(const TerrainGenOptions& o, SplitMix& rng) {
  const double size = sizeOf(o), res = resolutionOf(o);
  const Axis a = axis(size, res);
  const RollingTop top(o.amplitude, rng.next(), a, a);
  HeightGrid g = sampleGrid(a, a, [&](double x, double y) { return top(x, y); });
  for (const Boulder& b : placeBoulders(o, size, countOf(o), rng)) {
    // a flat-topped, steep-sided bump h (1 - t^4)^2, t = distance / r: smooth at its foot
    const int ix0 = std::max(0, static_cast<int>(std::ceil((b.x - b.r - a.start) / a.spacing)));
    const int ix1 = std::min(a.samples - 1, static_cast<int>((b.x + b.r - a.start) / a.spacing));
    const int iy0 = std::max(0, static_cast<int>(std::ceil((b.y - b.r - a.start) / a.spacing)));
    const int iy1 = std::min(a.samples - 1, static_cast<int>((b.y + b.r - a.start) / a.spacing));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double t =
            std::hypot(a.start + ix * a.spacing - b.x, a.start + iy * a.spacing - b.y) / b.r;
        if (t >= 1) continue;
        const double u = 1 - t * t * t * t;
        float& z = g.z[static_cast<size_t>(iy) * g.nx + ix];
        z = static_cast<float>(static_cast<double>(z) + b.h * u * u);
      }
  }
  return g;
}

}  // namespace

const std::vector<std::string>& terrainKinds() {
  static const std::vector<std::string> kKinds = {"hills",      "forest",      "ramp",
                                                  "tilt_table", "flat",        "pits",
                                                  "terrace",    "knife_ridge", "boulders"};
  return kKinds;
}

std::optional<TerrainGenProblem> checkTerrainGen(const TerrainGenOptions& o) {
  Checks c;
  const std::string& kind = o.kind;
  const double res = resolutionOf(o), size = sizeOf(o), angle = angleOf(o);
  const int count = countOf(o);
  c.range("resolution", res, 0.01, false, 10, false, "m");
  if (kind == "knife_ridge")
    c.range("angle_deg", angle, 0, true, 89, false, "deg");
  else
    c.range("angle_deg", angle, 0, false, 80, false, "deg");
  c.range("length", o.length, 0, true, 1000, false, "m");
  c.range("width", o.width, 0, true, 1000, false, "m");
  c.range("size", size, 0, true, kMaxSize, false, "m");
  // the new kinds' fields, each against its own limits whatever the kind
  c.range("amplitude", o.amplitude, 0, false, kMaxSize, true, "m");
  c.count("count", count, 1, kMaxCount);
  c.range("pit_size", o.pit_size, 0, true, kMaxSize, true, "m");
  c.range("depth", o.depth, 0, true, kMaxSize, true, "m");
  c.range("ramp_deg", o.ramp_deg, 0, false, 89, false, "deg");
  c.count("steps", o.steps, 1, kMaxSteps);
  c.range("step_height", o.step_height, 0, true, kMaxSize, true, "m");
  c.range("ramp_width", o.ramp_width, 0, false, kMaxSize, false, "m");
  c.range("height", o.height, 0, true, kMaxSize, true, "m");
  c.range("crest_width", o.crest_width, 0, false, kMaxSize, true, "m");
  c.range("pass_width", o.pass_width, 0, false, kMaxSize, true, "m");
  c.range("radius_min", o.radius_min, 0, true, kMaxSize, true, "m");
  c.range("radius_max", o.radius_max, o.radius_min, false, kMaxSize, true, "m (from radius_min)");
  c.range("height_min", o.height_min, 0, true, kMaxSize, true, "m");
  c.range("height_max", o.height_max, o.height_min, false, kMaxSize, true, "m (from height_min)");
  if (c.first) return c.first;

  // against the size and each other, for the kind that uses them
  if (kind == "pits" || kind == "boulders")
    c.range("amplitude", o.amplitude, 0, false, size, true, "m (below size)");
  if (kind == "pits") {
    c.range("pit_size", o.pit_size, 0, true, size / count, true,
            "m (below size / count, so rims separate the pits)");
    c.range("depth", o.depth, 0, true, size, true, "m (below size)");
    if (o.ramp_deg > 0) {
      c.require(o.pit_size > kPitRampWidth, "pit_size", o.pit_size,
                "more than the 2 m ramp's width with ramp_deg > 0");
      const double least = radToDeg(std::atan((o.depth + o.amplitude) / o.pit_size));
      c.require(o.ramp_deg >= least, "ramp_deg", o.ramp_deg,
                "0 (no ramp) or at least " + fmt(least) +
                    " deg, so the ramp reaches the floor within pit_size");
    }
  }
  if (kind == "terrace") {
    const int cells = std::max(1, static_cast<int>(std::lround(size / res)));
    const int most = std::max(0, (cells / 2 - 1) / 2);  // flats of at least 2 cells
    c.require(o.steps <= most, "steps", o.steps,
              "at most " + std::to_string(most) + " for size " + fmt(size) + " m at resolution " +
                  fmt(res) + " m (each of the 2 x steps + 1 flats at least 2 grid cells wide)");
    c.range("step_height", o.step_height, 0, true, size / o.steps, true,
            "m (below size / steps, so the plateau stays below size)");
    c.range("ramp_width", o.ramp_width, 0, false, size, false, "m (at most size)");
  }
  if (kind == "knife_ridge") {
    c.range("height", o.height, 0, true, size, true, "m (below size)");
    c.range("crest_width", o.crest_width, 0, false, size, true, "m (below size)");
    c.range("pass_width", o.pass_width, 0, false, size, true, "m (below size)");
    const double fits = 0.5 * (size - o.crest_width) * tanDeg(angle);
    c.require(o.height < fits, "height", o.height,
              "below " + fmt(fits) + " m, so the ridge (crest_width + 2 height / tan angle_deg " +
                  "wide) fits in size");
  }
  if (kind == "boulders") {
    c.range("radius_max", o.radius_max, o.radius_min, false, 0.5 * size, true,
            "m (from radius_min, below size / 2)");
    c.range("height_max", o.height_max, o.height_min, false, size, true,
            "m (from height_min, below size)");
  }
  if (c.first) return c.first;
  const double samples = gridSamples(o);
  if (samples > kMaxGenSamples) {
    std::ostringstream os;
    os << "a spacing that keeps the grid within 4e7 samples (this one has " << samples << ")";
    c.require(false, "resolution", res, os.str());
  }
  return c.first;
}

Terrain generateTerrain(const TerrainGenOptions& opt) {
  const auto& kinds = terrainKinds();
  if (std::find(kinds.begin(), kinds.end(), opt.kind) == kinds.end())
    throw InputError("terrain gen: kind '" + opt.kind +
                     "'; expected hills, forest, ramp, tilt_table, flat, pits, terrace, "
                     "knife_ridge or boulders");
  if (const auto p = checkTerrainGen(opt))
    throw InputError("terrain gen: " + p->field + " = " + fmt(p->value) + "; expected " +
                     p->expected);
  const double res = resolutionOf(opt);

  Terrain t;
  t.source = "generated:" + opt.kind + " seed=" + std::to_string(opt.seed);
  SplitMix rng{opt.seed};
  HeightGrid g;
  const double tilt = tanDeg(angleOf(opt));
  if (opt.kind == "hills") {
    g = noiseGrid(kHillsWidth, kHillsLength, res, kHillsOctaves, rng.next(), kHillsZMin,
                  kHillsZMax);
  } else if (opt.kind == "forest") {
    g = noiseGrid(kForestWidth, kForestLength, res, kForestOctaves, rng.next(), kForestZMin,
                  kForestZMax);
  } else if (opt.kind == "ramp") {
    // spacing divides the incline exactly, so its kinks fall on grid lines
    const int cells = std::max(1, static_cast<int>(std::lround(opt.length / res)));
    const double dx = opt.length / cells;
    const int before = static_cast<int>(std::lround(kRampApproach / dx));
    const int after = static_cast<int>(std::lround(kRampTop / dx));
    const Axis ax{before + cells + after + 1, dx, -before * dx};
    g = sampleGrid(ax, axis(opt.width, res),
                   [&](double x, double) { return std::clamp(x, 0.0, opt.length) * tilt; });
  } else if (opt.kind == "tilt_table") {
    const Axis a = axis(sizeOf(opt), res);
    g = sampleGrid(a, a, [&](double, double y) { return y * tilt; });
  } else if (opt.kind == "pits") {
    g = pitsGrid(opt, rng.next());
  } else if (opt.kind == "terrace") {
    g = terraceGrid(opt);
  } else if (opt.kind == "knife_ridge") {
    g = knifeRidgeGrid(opt);
  } else if (opt.kind == "boulders") {
    g = bouldersGrid(opt, rng);
  } else {  // flat
    const Axis a = axis(sizeOf(opt), res);
    g = sampleGrid(a, a, [](double, double) { return 0.0; });
  }
  t.ground = gridMesh(g);
  t.grid = std::move(g);
  if (opt.kind == "forest") addForestObstacles(t, rng);
  return t;
}

}  // namespace hapsim::engine
