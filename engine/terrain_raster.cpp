#include "engine/terrain_raster.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <queue>
#include <sstream>

#include "core/input_error.h"
#include "core/units.h"
#include "engine/text.h"

namespace hapsim::engine {
namespace {

// a region edge this close (in samples) to a sample keeps it
constexpr double kEdgeSlack = 1e-6;
// values at or beyond this magnitude are never heights (float max sentinels, overflow)
constexpr double kHugeValue = 1e30;
// nodata values files use without declaring them (SRTM voids, USGS, ESRI's -9999): never a height
// on any body we drive on, so nodata whether declared or not
constexpr double kUndeclaredSentinels[] = {-32768.0, -32767.0, -9999.0};
// a file without a CRS whose pixels are smaller than this (in its units) and whose corners lie
// within +-180, +-90 is taken to be in degrees that lost their CRS, and refused
constexpr double kDegreeLikePixel = 0.01;
// TIFF blocks of the read window whose declared size is checked against the file's
constexpr long kMaxBlockChecks = 100000;
// any format: GDAL allocates a whole block to read part of it, so a block larger than this and
// than kMaxBlockExpansion times the file is refused (a small XPM declaring a 4 GB image block)
constexpr double kMaxBlockBytes = 256.0 * (1 << 20);
constexpr double kMaxBlockExpansion = 64;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

std::string range(double a, double b) { return fmt(a) + ".." + fmt(b); }

// GDAL's messages while it lives: failures kept for our one-line errors, warnings passed on
class GdalMessages {
 public:
  GdalMessages() { CPLPushErrorHandlerEx(&GdalMessages::handle, this); }
  ~GdalMessages() { CPLPopErrorHandler(); }
  GdalMessages(const GdalMessages&) = delete;
  GdalMessages& operator=(const GdalMessages&) = delete;

  std::string failure() const {
    return failures_.empty() ? std::string("no reason given") : failures_.front();
  }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  static void CPL_STDCALL handle(CPLErr cls, CPLErrorNum, const char* msg) {
    auto* self = static_cast<GdalMessages*>(CPLGetErrorHandlerUserData());
    if (!self) return;
    const std::string m = oneLine(msg ? msg : "");
    if (cls == CE_Warning)
      self->warnings_.push_back(m);
    else if (cls == CE_Failure || cls == CE_Fatal)
      self->failures_.push_back(m);
  }
  std::vector<std::string> failures_, warnings_;
};

void registerGdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

bool isUnsignedInt(GDALDataType t) { return t == GDT_Byte || t == GDT_UInt16 || t == GDT_UInt32; }

// metres per unit of a band's height unit; 0 when the unit is not one we know
double heightUnit(const std::string& unit) {
  const std::string u = lower(unit);
  if (u.empty() || u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters")
    return 1.0;
  if (u == "ft" || u == "foot" || u == "feet" || u == "international foot") return 0.3048;
  if (u == "us-ft" || u == "ftus" || u == "us survey foot" || u == "us_survey_foot")
    return 1200.0 / 3937.0;
  if (u == "cm" || u == "centimetre" || u == "centimeter") return 0.01;
  if (u == "mm" || u == "millimetre" || u == "millimeter") return 0.001;
  return 0.0;
}

void checkOptions(const std::string& path, const TerrainLoadOptions& opt) {
  if (opt.up_axis != UpAxis::kAuto)
    fail(path, "up_axis applies to mesh files; expected none for a raster (its heights are Z up)");
  if (!(std::isfinite(opt.scale) && opt.scale > 0))
    fail(path, "scale " + fmt(opt.scale) + "; expected a finite number > 0");
  if (!opt.offset.allFinite()) fail(path, "offset is not finite; expected finite x, y, z (m)");
  const RasterLoadOptions& r = opt.raster;
  if (r.size && !(r.size->allFinite() && r.size->minCoeff() > 0))
    fail(path, "size " + fmt(r.size->x()) + " x " + fmt(r.size->y()) +
                   " m; expected two finite lengths > 0");
  if (r.height_range && !(r.height_range->allFinite() && r.height_range->x() < r.height_range->y()))
    fail(path, "height_range " + range(r.height_range->x(), r.height_range->y()) +
                   " m; expected finite min < max");
  if (r.region && !(r.region->min().allFinite() && r.region->max().allFinite() &&
                    (r.region->max() - r.region->min()).minCoeff() > 0))
    fail(path, "region x " + range(r.region->min().x(), r.region->max().x()) + ", y " +
                   range(r.region->min().y(), r.region->max().y()) +
                   " m; expected finite min < max on both axes");
  if (r.resample && !(std::isfinite(*r.resample) && *r.resample > 0))
    fail(path, "resample " + fmt(*r.resample) + " m; expected a finite spacing > 0");
}

// which band holds the heights and how its values become heights
struct BandPlan {
  GDALRasterBand* band = nullptr;
  GDALDataType type = GDT_Unknown;
  bool dn = false;                          // pixel values 0..full_scale map onto height_range
  double full_scale = 0;                    // dn: the largest pixel value
  const GDALColorTable* palette = nullptr;  // values are palette indices (grey entries)
  std::array<GDALRasterBand*, 2> other_rgb{nullptr, nullptr};  // green, blue: checked grey
  std::optional<double> declared_nodata;
  double value_scale = 1, value_offset = 0, unit = 1;  // heights = (v * scale + offset) * unit
};

BandPlan planBand(GDALDataset& ds, const std::string& path, const RasterLoadOptions& opt,
                  bool georeferenced, std::vector<std::string>& warnings) {
  BandPlan p;
  const int bands = ds.GetRasterCount();
  if (bands < 1) fail(path, "no raster bands; expected a band of heights");
  p.band = ds.GetRasterBand(1);
  p.type = p.band->GetRasterDataType();
  const auto interp = [&](int i) { return ds.GetRasterBand(i)->GetColorInterpretation(); };
  if (bands >= 3 && interp(1) == GCI_RedBand && interp(2) == GCI_GreenBand &&
      interp(3) == GCI_BlueBand) {
    p.other_rgb = {ds.GetRasterBand(2), ds.GetRasterBand(3)};
    if (bands > 3)
      warnings.push_back("ignored " + std::to_string(bands - 3) + " band(s) after RGB");
  } else if (bands == 2 && interp(2) == GCI_AlphaBand) {
    warnings.push_back("ignored the alpha band");
  } else if (bands > 1) {
    warnings.push_back(std::to_string(bands) + " bands; heights from band 1");
  }
  if (p.band->GetColorInterpretation() == GCI_PaletteIndex) p.palette = p.band->GetColorTable();

  int ok = 0;
  const double nd = p.band->GetNoDataValue(&ok);
  if (ok) p.declared_nodata = nd;

  const std::string type_name = GDALGetDataTypeName(p.type);
  if (opt.height_range) {
    if (!isUnsignedInt(p.type))
      fail(path, "height_range applies to unsigned 8/16-bit images; this band is " + type_name +
                     " and holds heights (change them with scale or offset)");
    p.dn = true;
    int bits = GDALGetDataTypeSizeBits(p.type);
    if (p.palette) bits = 8;  // grey palette entries are 0..255
    if (const char* nbits = p.band->GetMetadataItem("NBITS", "IMAGE_STRUCTURE"))
      bits = std::clamp(std::atoi(nbits), 1, bits);
    p.full_scale = std::ldexp(1.0, bits) - 1.0;
  } else {
    std::string missing;
    if (!georeferenced && !opt.size) missing = "size = {x, y} (m)";
    if (!georeferenced && isUnsignedInt(p.type))
      missing += std::string(missing.empty() ? "" : " and ") + "height_range = {min, max} (m)";
    if (!missing.empty())
      fail(path, std::to_string(GDALGetDataTypeSizeBits(p.type)) +
                     "-bit image with no georeferencing: its metric scale is not in the file; "
                     "expected " +
                     missing + " (CLI: --size X,Y --height-range MIN,MAX)");
    p.value_scale = p.band->GetScale(&ok);
    if (!ok) p.value_scale = 1;
    p.value_offset = p.band->GetOffset(&ok);
    if (!ok) p.value_offset = 0;
    const std::string unit = p.band->GetUnitType() ? p.band->GetUnitType() : "";
    p.unit = heightUnit(unit);
    if (p.unit == 0)
      fail(path, "height unit '" + unit + "'; expected m, ft, US survey foot, cm, mm or none");
    if (!std::isfinite(p.value_scale) || !std::isfinite(p.value_offset) || p.value_scale == 0)
      fail(path, "band scale " + fmt(p.value_scale) + ", offset " + fmt(p.value_offset) +
                     "; expected a finite nonzero scale and a finite offset");
  }
  return p;
}

// how pixel columns and rows become the raster's own frame (m)
struct Frame {
  double dx = 0, dy = 0;  // sample spacing (m)
  bool flip_x = false;    // column 0 is the largest x
  bool flip_y = true;     // row 0 is the largest y (north-up)
  Eigen::Vector2d map_centre{0, 0};
  std::string crs, text;
  // geographic: latitude (deg) of a row, and the centre latitude; NaN otherwise
  double lat0_deg = NAN, lat_row0_deg = NAN, lat_per_row_deg = NAN;
};

Frame makeFrame(GDALDataset& ds, const std::string& path, const RasterLoadOptions& opt,
                const std::array<double, 6>* gt, std::vector<std::string>& warnings) {
  Frame f;
  const int w = ds.GetRasterXSize(), h = ds.GetRasterYSize();
  const OGRSpatialReference* srs = gt ? ds.GetSpatialRef() : nullptr;
  if (srs && srs->GetName()) f.crs = srs->GetName();
  if (gt) {
    f.flip_x = (*gt)[1] < 0;
    f.flip_y = (*gt)[5] < 0;
    f.map_centre = {(*gt)[0] + (*gt)[1] * w / 2.0, (*gt)[3] + (*gt)[5] * h / 2.0};
  } else {
    f.map_centre = {(w - 1) / 2.0, (h - 1) / 2.0};  // pixel coordinates
  }
  if (opt.size) {
    f.dx = opt.size->x() / (w - 1);
    f.dy = opt.size->y() / (h - 1);
    f.text = "size " + fmt(opt.size->x()) + " x " + fmt(opt.size->y()) + " m given: " + fmt(f.dx) +
             " x " + fmt(f.dy) + " m per pixel";
    if (gt)
      warnings.push_back("size overrides the file's georeferencing (" +
                         (f.crs.empty() ? std::string("no CRS") : "CRS '" + f.crs + "'") +
                         ", pixel " + fmt(std::abs((*gt)[1])) + " x " + fmt(std::abs((*gt)[5])) +
                         " units)");
    return f;
  }
  // gt is set: planBand refused a raster with neither size nor georeferencing
  double kx = 1, ky = 1;  // metres per file unit along x, y
  if (!srs) {
    // degrees with the CRS lost (an .asc without its .prj) would become a terrain of millimetres
    const double x0 = (*gt)[0], x1 = (*gt)[0] + (*gt)[1] * w;
    const double y0 = (*gt)[3], y1 = (*gt)[3] + (*gt)[5] * h;
    const double px = std::max(std::abs((*gt)[1]), std::abs((*gt)[5]));
    if (px < kDegreeLikePixel && std::max(std::abs(x0), std::abs(x1)) <= 180 &&
        std::max(std::abs(y0), std::abs(y1)) <= 90)
      fail(path, "no CRS, pixel size " + fmt(std::abs((*gt)[1])) + " x " + fmt(std::abs((*gt)[5])) +
                     " and corners within lon/lat range (x " +
                     range(std::min(x0, x1), std::max(x0, x1)) + ", y " +
                     range(std::min(y0, y1), std::max(y0, y1)) +
                     "): degrees without their CRS?; expected a CRS (a .prj beside it, or "
                     "gdal_edit -a_srs EPSG:4326) or size = {x, y}");
    f.text = "no CRS: pixel size taken as metres";
    warnings.push_back("the file has no CRS; its pixel size is taken as metres");
  } else if (srs->IsGeographic()) {
    const double deg_per_unit = srs->GetAngularUnits(nullptr) / kDegToRad;
    OGRErr err = OGRERR_NONE;
    const double a = srs->GetSemiMajor(&err);
    const double inv_f = srs->GetInvFlattening(&err);
    const double fl = inv_f > 0 ? 1.0 / inv_f : 0.0;
    const double e2 = fl * (2 - fl);
    const double lat0 = f.map_centre.y() * deg_per_unit;
    const double lon0 = f.map_centre.x() * deg_per_unit;
    const double lat_top = (*gt)[3] * deg_per_unit,
                 lat_bottom = ((*gt)[3] + (*gt)[5] * h) * deg_per_unit;
    if (!(std::abs(lat_top) <= 90 && std::abs(lat_bottom) <= 90) || !(a > 0))
      fail(path, "geographic CRS '" + f.crs + "' with latitudes " + range(lat_bottom, lat_top) +
                     " deg; expected latitudes within -90..90");
    const double phi0 = lat0 * kDegToRad;
    const double s = std::sin(phi0);
    const double wq = 1 - e2 * s * s;
    const double n_radius = a / std::sqrt(wq);                    // prime vertical
    const double m_radius = a * (1 - e2) / (wq * std::sqrt(wq));  // meridian
    kx = n_radius * std::cos(phi0) * kDegToRad * deg_per_unit;
    ky = m_radius * kDegToRad * deg_per_unit;
    f.lat0_deg = lat0;
    f.lat_row0_deg = ((*gt)[3] + 0.5 * (*gt)[5]) * deg_per_unit;
    f.lat_per_row_deg = (*gt)[5] * deg_per_unit;
    f.text = "geographic CRS '" + f.crs + "' -> local equirectangular frame about lat " +
             fmt(lat0, 8) + ", lon " + fmt(lon0, 9) + " deg: " + fmt(kx / deg_per_unit, 8) +
             " m per deg east, " + fmt(ky / deg_per_unit, 8) +
             " m per deg north (a = " + fmt(a, 10) + " m, 1/f = " + fmt(inv_f, 12) + ")";
  } else if (srs->IsProjected() || srs->IsLocal()) {
    kx = ky = srs->GetLinearUnits(nullptr);
    if (!(kx > 0)) fail(path, "CRS '" + f.crs + "' has no linear unit; expected metres or feet");
    f.text = "projected CRS '" + f.crs + "', " + fmt(kx) + " m per unit";
  } else {
    fail(path, "CRS '" + f.crs +
                   "' is neither projected nor geographic; expected a projected CRS (metres) "
                   "or a geographic one (degrees)");
  }
  f.dx = std::abs((*gt)[1]) * kx;
  f.dy = std::abs((*gt)[5]) * ky;
  return f;
}

// index window of the grid (ix along +x, iy along +y) that `region` keeps
struct Window {
  int ix0 = 0, iy0 = 0, nx = 0, ny = 0;
};

Window makeWindow(const std::string& path, int w, int h, const Frame& f,
                  const std::optional<Eigen::AlignedBox2d>& region) {
  Window win{0, 0, w, h};
  if (!region) return win;
  const double x0 = -(w - 1) * f.dx / 2, y0 = -(h - 1) * f.dy / 2;  // sample (0, 0)
  // the file covers its samples and half a pixel around them
  const Eigen::AlignedBox2d cover(Eigen::Vector2d(x0 - f.dx / 2, y0 - f.dy / 2),
                                  Eigen::Vector2d(-x0 + f.dx / 2, -y0 + f.dy / 2));
  const double tol = kEdgeSlack * std::max(f.dx, f.dy);
  const Eigen::AlignedBox2d& r = *region;
  if (r.min().x() < cover.min().x() - tol || r.min().y() < cover.min().y() - tol ||
      r.max().x() > cover.max().x() + tol || r.max().y() > cover.max().y() + tol)
    fail(path, "region x " + range(r.min().x(), r.max().x()) + ", y " +
                   range(r.min().y(), r.max().y()) + " m reaches outside the raster (x " +
                   range(cover.min().x(), cover.max().x()) + ", y " +
                   range(cover.min().y(), cover.max().y()) +
                   " m, centred on the file); expected a window inside it");
  const int ix0 = std::max(0, static_cast<int>(std::ceil((r.min().x() - x0) / f.dx - kEdgeSlack)));
  const int ix1 =
      std::min(w - 1, static_cast<int>(std::floor((r.max().x() - x0) / f.dx + kEdgeSlack)));
  const int iy0 = std::max(0, static_cast<int>(std::ceil((r.min().y() - y0) / f.dy - kEdgeSlack)));
  const int iy1 =
      std::min(h - 1, static_cast<int>(std::floor((r.max().y() - y0) / f.dy + kEdgeSlack)));
  win = {ix0, iy0, ix1 - ix0 + 1, iy1 - iy0 + 1};
  if (win.nx < 2 || win.ny < 2)
    fail(path, "region x " + range(r.min().x(), r.max().x()) + ", y " +
                   range(r.min().y(), r.max().y()) + " m holds " +
                   std::to_string(std::max(win.nx, 0)) + " x " +
                   std::to_string(std::max(win.ny, 0)) + " samples (pixel " + fmt(f.dx) + " x " +
                   fmt(f.dy) + " m); expected at least 2 x 2");
  return win;
}

// nodata cells: the declared value, NaN/Inf, huge values, and (with nothing declared) the usual
// undeclared sentinels; counts per value for the message
struct NodataTally {
  long cells = 0;
  std::map<double, long> by_value;  // NaN is counted under the key 0 of `nan`
  long nan = 0;
  bool declared_hit = false;
};

bool isNodata(double v, const BandPlan& p, NodataTally& tally) {
  if (std::isnan(v)) {
    ++tally.nan;
    ++tally.cells;
    return true;
  }
  bool bad = false;
  if (p.declared_nodata) {
    const double nd = *p.declared_nodata;
    if (v == nd || static_cast<float>(v) == static_cast<float>(nd)) {
      bad = true;
      tally.declared_hit = true;
    }
  }
  if (!bad && !p.dn) {
    bad = !std::isfinite(v) || std::abs(v) >= kHugeValue;
    for (double s : kUndeclaredSentinels) bad = bad || v == s;
  }
  if (bad) {
    ++tally.cells;
    ++tally.by_value[v];
  }
  return bad;
}

// fills the cells with valid[i] == 0 from the valid cells around them: first ring by ring inward
// (each cell the mean of its 8 neighbours filled or valid before its ring: a multi-source BFS
// order), then kNodataRelaxSweeps Jacobi sweeps of the 4-neighbour mean over the filled cells
// only, the valid cells held fixed, which relaxes them towards the membrane (Laplace)
// interpolant. Both steps average, so filled heights stay within the valid heights' range.
void fillNodata(std::vector<float>& z, std::vector<uint8_t> valid, int nx, int ny) {
  const auto idx = [nx](int x, int y) { return static_cast<size_t>(y) * nx + x; };
  std::vector<int> dist(z.size(), -1);
  std::vector<size_t> order;
  std::queue<size_t> q;
  for (size_t i = 0; i < z.size(); ++i)
    if (valid[i]) {
      dist[i] = 0;
      q.push(i);
    }
  while (!q.empty()) {
    const size_t i = q.front();
    q.pop();
    const int x = static_cast<int>(i % nx), y = static_cast<int>(i / nx);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = x + dx, v = y + dy;
        if ((dx == 0 && dy == 0) || u < 0 || v < 0 || u >= nx || v >= ny) continue;
        const size_t j = idx(u, v);
        if (dist[j] >= 0) continue;
        dist[j] = dist[i] + 1;
        order.push_back(j);
        q.push(j);
      }
  }
  // BFS order is ring order; a cell averages its neighbours from earlier rings
  for (size_t j : order) {
    const int x = static_cast<int>(j % nx), y = static_cast<int>(j / nx);
    double sum = 0;
    int n = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = x + dx, v = y + dy;
        if (u < 0 || v < 0 || u >= nx || v >= ny) continue;
        const size_t k = idx(u, v);
        if (dist[k] >= 0 && dist[k] < dist[j]) {
          sum += z[k];
          ++n;
        }
      }
    z[j] = static_cast<float>(sum / n);
  }
  std::vector<float> next(order.size());
  for (int sweep = 0; sweep < kNodataRelaxSweeps; ++sweep) {
    for (size_t k = 0; k < order.size(); ++k) {
      const int x = static_cast<int>(order[k] % nx), y = static_cast<int>(order[k] / nx);
      double sum = 0;
      int n = 0;
      if (x > 0) sum += z[idx(x - 1, y)], ++n;
      if (x + 1 < nx) sum += z[idx(x + 1, y)], ++n;
      if (y > 0) sum += z[idx(x, y - 1)], ++n;
      if (y + 1 < ny) sum += z[idx(x, y + 1)], ++n;
      next[k] = static_cast<float>(sum / n);
    }
    for (size_t k = 0; k < order.size(); ++k) z[order[k]] = next[k];
  }
}

// separable tent-filter weights from n_in samples to n_out over the same span: linear
// interpolation when refining, a tent as wide as the output spacing when coarsening
struct Tap {
  int i;
  double w;
};

std::vector<std::vector<Tap>> tentTaps(int n_in, int n_out) {
  const double step = static_cast<double>(n_in - 1) / (n_out - 1);
  const double support = std::max(1.0, step);
  std::vector<std::vector<Tap>> taps(n_out);
  for (int j = 0; j < n_out; ++j) {
    const double u = j * step;
    const int lo = std::max(0, static_cast<int>(std::ceil(u - support)));
    const int hi = std::min(n_in - 1, static_cast<int>(std::floor(u + support)));
    double total = 0;
    for (int i = lo; i <= hi; ++i) {
      const double w = 1.0 - std::abs(i - u) / support;
      if (w > 0) {
        taps[j].push_back({i, w});
        total += w;
      }
    }
    for (Tap& t : taps[j]) t.w /= total;
  }
  return taps;
}

std::vector<float> resampleGrid(const std::vector<float>& z, int nx, int ny, int mx, int my) {
  const auto tx = tentTaps(nx, mx), ty = tentTaps(ny, my);
  std::vector<float> rows(static_cast<size_t>(mx) * ny);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < mx; ++x) {
      double s = 0;
      for (const Tap& t : tx[x]) s += t.w * z[static_cast<size_t>(y) * nx + t.i];
      rows[static_cast<size_t>(y) * mx + x] = static_cast<float>(s);
    }
  std::vector<float> out(static_cast<size_t>(mx) * my);
  for (int y = 0; y < my; ++y)
    for (int x = 0; x < mx; ++x) {
      double s = 0;
      for (const Tap& t : ty[y]) s += t.w * rows[static_cast<size_t>(t.i) * mx + x];
      out[static_cast<size_t>(y) * mx + x] = static_cast<float>(s);
    }
  return out;
}

std::string count(long n, long of) {
  return std::to_string(n) + " of " + std::to_string(of) + " (" +
         fmt(100.0 * static_cast<double>(n) / static_cast<double>(of), 3) + "%)";
}

}  // namespace

bool isRasterPath(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  return std::find_if(std::begin(kRasterExtensions), std::end(kRasterExtensions),
                      [&](const char* e) { return ext == e; }) != std::end(kRasterExtensions);
}

Terrain loadRasterTerrain(const std::string& path, const TerrainLoadOptions& opt) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file; expected a terrain raster file");
  if (!fs::is_regular_file(path, ec))
    fail(path, "not a regular file; expected a terrain raster file");
  checkOptions(path, opt);
  const RasterLoadOptions& ro = opt.raster;

  registerGdal();
  GdalMessages gdal;
  GDALDatasetUniquePtr ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR,
                        nullptr, nullptr, nullptr));
  if (!ds)
    fail(path, "cannot read (" + gdal.failure() +
                   "); expected a raster GDAL reads (PNG, BMP, GeoTIFF, ESRI ASCII, ...)");
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  if (w < 2 || h < 2)
    fail(path, std::to_string(w) + " x " + std::to_string(h) + " pixels; expected at least 2 x 2");

  std::array<double, 6> gt{};
  const bool georeferenced = ds->GetGeoTransform(gt.data()) == CE_None;
  if (georeferenced && (gt[2] != 0 || gt[4] != 0))
    fail(path, "rotated or sheared georeferencing (geotransform terms " + fmt(gt[2]) + ", " +
                   fmt(gt[4]) + "); expected a north-up raster (gdalwarp it first)");
  if (georeferenced && (gt[1] == 0 || gt[5] == 0 || !std::isfinite(gt[1]) || !std::isfinite(gt[5])))
    fail(path, "pixel size " + fmt(gt[1]) + " x " + fmt(gt[5]) + "; expected nonzero");

  Terrain t;
  t.source = path;
  BandPlan plan = planBand(*ds, path, ro, georeferenced, t.warnings);
  const Frame frame = makeFrame(*ds, path, ro, georeferenced ? &gt : nullptr, t.warnings);
  if ((w - 1) * frame.dx > kMaxRasterExtentM || (h - 1) * frame.dy > kMaxRasterExtentM)
    fail(path, "extent " + fmt((w - 1) * frame.dx) + " x " + fmt((h - 1) * frame.dy) +
                   " m; expected at most " + fmt(kMaxRasterExtentM) + " m per axis");
  const Window win = makeWindow(path, w, h, frame, ro.region);
  const long cells = static_cast<long>(win.nx) * win.ny;
  if (cells > kMaxRasterReadSamples)
    fail(path, std::to_string(win.nx) + " x " + std::to_string(win.ny) +
                   " pixels to read; expected at most " + std::to_string(kMaxRasterReadSamples) +
                   " (crop with region)");

  // file window
  const int col0 = frame.flip_x ? w - win.ix0 - win.nx : win.ix0;
  const int row0 = frame.flip_y ? h - win.iy0 - win.ny : win.iy0;
  if (!std::isnan(frame.lat0_deg)) {
    const double lat_a = frame.lat_row0_deg + frame.lat_per_row_deg * row0;
    const double lat_b = frame.lat_row0_deg + frame.lat_per_row_deg * (row0 + win.ny - 1);
    const double c0 = std::cos(frame.lat0_deg * kDegToRad);
    const double err = std::max(std::abs(std::cos(lat_a * kDegToRad) / c0 - 1),
                                std::abs(std::cos(lat_b * kDegToRad) / c0 - 1));
    if (err > kMaxGeographicScaleError)
      fail(path, "geographic CRS '" + frame.crs + "' over latitudes " +
                     range(std::min(lat_a, lat_b), std::max(lat_a, lat_b)) +
                     " deg: a local frame about lat " + fmt(frame.lat0_deg) +
                     " stretches east-west distances by up to " + fmt(100 * err, 3) +
                     "%; expected at most " + fmt(100 * kMaxGeographicScaleError) +
                     "% (reproject it: gdalwarp -t_srs <a UTM zone>; or crop rows near lat " +
                     fmt(frame.lat0_deg) + " with region)");
    t.warnings.push_back("geographic CRS '" + frame.crs +
                         "' converted to a local metric frame (east-west scale off by up to " +
                         fmt(100 * err, 3) + "% at the north/south edges)");
  }

  std::error_code size_ec;
  const auto file_bytes = static_cast<double>(fs::file_size(path, size_ec));
  std::vector<double> raw(static_cast<size_t>(cells));
  const auto readBand = [&](GDALRasterBand* band, std::vector<double>& buf) {
    // a 2 kB TIFF declaring a 4 GB strip made GDAL allocate it (35 s, 4 GB) before failing: a
    // TIFF block (strip or tile) the file says is larger than the file itself is refused. At
    // most kMaxBlockChecks blocks of the window are looked at.
    int bx = 1, by = 1;
    band->GetBlockSize(&bx, &by);
    bx = std::max(bx, 1);
    by = std::max(by, 1);
    long checked = 0;
    for (int yb = row0 / by; yb <= (row0 + win.ny - 1) / by && checked < kMaxBlockChecks; ++yb)
      for (int xb = col0 / bx; xb <= (col0 + win.nx - 1) / bx && checked < kMaxBlockChecks;
           ++xb, ++checked) {
        const std::string key = "BLOCK_SIZE_" + std::to_string(xb) + "_" + std::to_string(yb);
        const char* bytes = band->GetMetadataItem(key.c_str(), "TIFF");
        if (bytes && std::strtod(bytes, nullptr) > file_bytes)
          fail(path, "TIFF block (" + std::to_string(xb) + ", " + std::to_string(yb) + ") of " +
                         bytes + " bytes in a file of " + fmt(file_bytes) +
                         " bytes; expected blocks that fit the file");
      }
    // a pixel-interleaved file holds every band's samples in one block
    const int bands = band->GetDataset() ? std::max(band->GetDataset()->GetRasterCount(), 1) : 1;
    const double block_bytes = static_cast<double>(bx) * static_cast<double>(by) * bands *
                               GDALGetDataTypeSizeBytes(band->GetRasterDataType());
    if (block_bytes > std::max(kMaxBlockBytes, kMaxBlockExpansion * file_bytes))
      fail(path, "raster block of " + std::to_string(bx) + " x " + std::to_string(by) +
                     " pixels (" + fmt(block_bytes / (1 << 20)) + " MB) in a file of " +
                     fmt(file_bytes) +
                     " bytes; expected blocks of at most 256 MB or 64 times the file");
    if (band->RasterIO(GF_Read, col0, row0, win.nx, win.ny, buf.data(), win.nx, win.ny, GDT_Float64,
                       0, 0, nullptr) != CE_None)
      fail(path, "cannot read pixels (" + gdal.failure() + "); expected a complete raster");
  };
  readBand(plan.band, raw);
  if (plan.other_rgb[0]) {
    std::vector<double> g(raw.size()), b(raw.size());
    readBand(plan.other_rgb[0], g);
    readBand(plan.other_rgb[1], b);
    const double full = std::ldexp(1.0, GDALGetDataTypeSizeBits(plan.type)) - 1.0;
    double spread = 0;
    for (size_t i = 0; i < raw.size(); ++i) {
      const double s = std::max(std::abs(raw[i] - g[i]), std::abs(raw[i] - b[i]));
      if (s > kMaxGreySpread * full)
        fail(path, "colour image: pixel (" + std::to_string(col0 + i % win.nx) + ", " +
                       std::to_string(row0 + i / win.nx) + ") is RGB " + fmt(raw[i]) + ", " +
                       fmt(g[i]) + ", " + fmt(b[i]) +
                       "; expected a greyscale heightmap (channels within " +
                       fmt(100 * kMaxGreySpread) + "% of full scale)");
      spread = std::max(spread, s);
    }
    if (spread > 0)
      t.warnings.push_back("RGB image: heights from the red channel (channels differ by up to " +
                           fmt(spread) + ")");
  }

  // heights in the grid's order (ix along +x, iy along +y), validity alongside
  std::vector<float> z(raw.size());
  std::vector<uint8_t> valid(raw.size(), 1);
  NodataTally tally;
  for (int rr = 0; rr < win.ny; ++rr)
    for (int cc = 0; cc < win.nx; ++cc) {
      double v = raw[static_cast<size_t>(rr) * win.nx + cc];
      const int ix = frame.flip_x ? win.nx - 1 - cc : cc;
      const int iy = frame.flip_y ? win.ny - 1 - rr : rr;
      const size_t i = static_cast<size_t>(iy) * win.nx + ix;
      if (isNodata(v, plan, tally)) {
        valid[i] = 0;
        continue;
      }
      if (plan.palette) {
        const GDALColorEntry* e = plan.palette->GetColorEntry(static_cast<int>(v));
        if (!e || e->c1 != e->c2 || e->c1 != e->c3)
          fail(path, "colour palette: pixel (" + std::to_string(col0 + cc) + ", " +
                         std::to_string(row0 + rr) + ") is entry " + fmt(v) +
                         (e ? " = RGB " + std::to_string(e->c1) + ", " + std::to_string(e->c2) +
                                  ", " + std::to_string(e->c3)
                            : std::string(" (missing)")) +
                         "; expected a greyscale heightmap");
        v = e->c1;
      }
      double height;
      if (plan.dn) {
        const Eigen::Vector2d& hr = *ro.height_range;
        height = hr.x() + (hr.y() - hr.x()) * std::min(v, plan.full_scale) / plan.full_scale;
      } else {
        height = (v * plan.value_scale + plan.value_offset) * plan.unit;
      }
      z[i] = static_cast<float>(height);
    }

  RasterInfo info;
  info.driver = ds->GetDriver() ? ds->GetDriver()->GetDescription() : "";
  info.width = w;
  info.height = h;
  info.band_type = GDALGetDataTypeName(plan.type);
  info.heights = plan.dn ? "dn" : "values";
  info.crs = frame.crs;
  info.frame = frame.text;
  info.pixel_dx = frame.dx;
  info.pixel_dy = frame.dy;
  info.map_centre = frame.map_centre;
  info.window = {col0, row0, win.nx, win.ny};
  info.nodata_cells = tally.cells;

  if (tally.cells > 0) {
    // the value to name: the declared one, else the most frequent sentinel, else NaN
    std::string what;
    if (tally.declared_hit) {
      info.nodata = plan.declared_nodata;
      what = "declared nodata " + fmt(*plan.declared_nodata);
    } else if (!tally.by_value.empty()) {
      const auto most =
          std::max_element(tally.by_value.begin(), tally.by_value.end(),
                           [](const auto& a, const auto& b) { return a.second < b.second; });
      info.nodata = most->first;
      what = "value " + fmt(most->first) +
             (plan.declared_nodata
                  ? ", a nodata sentinel besides the declared " + fmt(*plan.declared_nodata)
                  : std::string(", a nodata sentinel the file does not declare"));
    } else {
      info.nodata = NAN;
      what = "NaN";
    }
    if (tally.cells == cells)
      fail(path, "all " + std::to_string(cells) + " cells " + (ro.region ? "in the region " : "") +
                     "are nodata (" + what + "); expected heights");
    if (static_cast<double>(tally.cells) > kMaxNodataFraction * static_cast<double>(cells))
      fail(path, count(tally.cells, cells) + " cells " + (ro.region ? "in the region " : "") +
                     "are nodata (" + what + "); expected at most " +
                     fmt(100 * kMaxNodataFraction) + "% (crop the valid part with region)");
    fillNodata(z, valid, win.nx, win.ny);
    t.warnings.push_back("filled " + count(tally.cells, cells) + " nodata cells (" + what +
                         ") by membrane interpolation from the heights around them");
  }
  for (const std::string& m : gdal.warnings()) t.warnings.push_back("gdal: " + m);

  // resample over the same extent
  int nx = win.nx, ny = win.ny;
  double dx = frame.dx, dy = frame.dy;
  if (ro.resample) {
    const double lx = (nx - 1) * dx, ly = (ny - 1) * dy;
    const double mxd = std::round(lx / *ro.resample) + 1, myd = std::round(ly / *ro.resample) + 1;
    if (mxd * myd > static_cast<double>(kMaxRasterGridSamples))
      fail(path, "resample " + fmt(*ro.resample) + " m gives " + fmt(mxd) + " x " + fmt(myd) +
                     " samples; expected at most " + std::to_string(kMaxRasterGridSamples));
    const int mx = std::max(2, static_cast<int>(mxd)), my = std::max(2, static_cast<int>(myd));
    z = resampleGrid(z, nx, ny, mx, my);
    nx = mx;
    ny = my;
    dx = lx / (nx - 1);
    dy = ly / (ny - 1);
  } else if (cells > kMaxRasterGridSamples) {
    fail(path, std::to_string(nx) + " x " + std::to_string(ny) + " samples; expected at most " +
                   std::to_string(kMaxRasterGridSamples) +
                   " (crop with region or coarsen with resample)");
  }

  // the raster's own frame -> scale -> offset
  const double s = opt.scale;
  HeightGrid g;
  g.nx = nx;
  g.ny = ny;
  g.dx = dx * s;
  g.dy = dy * s;
  g.origin = Eigen::Vector2d(-(w - 1) * frame.dx / 2 + win.ix0 * frame.dx,
                             -(h - 1) * frame.dy / 2 + win.iy0 * frame.dy) *
                 s +
             opt.offset.head<2>();
  g.z = std::move(z);
  for (float& v : g.z) v = static_cast<float>(v * s + opt.offset.z());
  t.ground = gridMesh(g);
  t.grid = std::move(g);
  t.raster = std::move(info);
  return t;
}

}  // namespace hapsim::engine
