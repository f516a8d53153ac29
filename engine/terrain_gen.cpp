#include "engine/terrain_gen.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/input_error.h"
#include "engine/terrain_io.h"
#include "engine/terrain_shape.h"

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

void require(bool ok, const std::string& field, double value, const std::string& expected) {
  if (ok) return;
  std::ostringstream os;
  os << "terrain gen: " << field << " = " << value << "; expected " << expected;
  throw InputError(os.str());
}

}  // namespace

const std::vector<std::string>& terrainKinds() {
  static const std::vector<std::string> kKinds = {"hills", "forest", "ramp", "tilt_table", "flat"};
  return kKinds;
}

Terrain generateTerrain(const TerrainGenOptions& opt) {
  const auto& kinds = terrainKinds();
  if (std::find(kinds.begin(), kinds.end(), opt.kind) == kinds.end())
    throw InputError("terrain gen: kind '" + opt.kind +
                     "'; expected hills, forest, ramp, tilt_table or flat");
  const double res =
      opt.resolution.value_or(opt.kind == "forest" ? kForestResolution : kDefaultResolution);
  require(res >= 0.01 && res <= 10, "resolution", res, "0.01–10 m");
  require(opt.angle_deg >= 0 && opt.angle_deg <= 80, "angle_deg", opt.angle_deg, "0–80 deg");
  require(opt.length > 0 && opt.length <= 1000, "length", opt.length, "0–1000 m");
  require(opt.width > 0 && opt.width <= 1000, "width", opt.width, "0–1000 m");
  require(opt.size > 0 && opt.size <= 1000, "size", opt.size, "0–1000 m");

  Terrain t;
  t.source = "generated:" + opt.kind + " seed=" + std::to_string(opt.seed);
  SplitMix rng{opt.seed};
  HeightGrid g;
  const double tilt = std::tan(opt.angle_deg * M_PI / 180.0);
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
    const Axis a = axis(opt.size, res);
    g = sampleGrid(a, a, [&](double, double y) { return y * tilt; });
  } else {  // flat
    const Axis a = axis(opt.size, res);
    g = sampleGrid(a, a, [](double, double) { return 0.0; });
  }
  t.ground = gridMesh(g);
  t.grid = std::move(g);
  if (opt.kind == "forest") addForestObstacles(t, rng);
  return t;
}

}  // namespace hapsim::engine
