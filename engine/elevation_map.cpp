#include "engine/elevation_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/hash.h"
#include "core/input_error.h"

namespace hapsim::engine {
namespace {

constexpr float kNoPoint = -std::numeric_limits<float>::infinity();
constexpr float kNoLow = std::numeric_limits<float>::infinity();
constexpr int kMaxCountLimit = 65535;   // counts are uint16
constexpr int kMaxOverhangWindow = 10;  // cells

int floorToInt(double v) { return static_cast<int>(std::floor(v)); }
int positiveMod(int v, int m) { return ((v % m) + m) % m; }

}  // namespace

void validate(const ElevationMapDef& d, const std::string& where) {
  auto fail = [&](const char* field, double value, const char* expected) {
    char num[32];
    std::snprintf(num, sizeof num, "%g", value);
    throw InputError(where + "." + field + " = " + num + ": expected " + expected);
  };
  if (!(d.resolution > 0) || !std::isfinite(d.resolution))
    fail("resolution", d.resolution, "a finite value > 0 m");
  if (!(d.width >= 2 * d.resolution) || !std::isfinite(d.width))
    fail("width", d.width, "a finite value of at least 2 cells");
  if (!(d.height >= 2 * d.resolution) || !std::isfinite(d.height))
    fail("height", d.height, "a finite value of at least 2 cells");
  if (!(d.fusion_gate > 0)) fail("fusion_gate", d.fusion_gate, "a value > 0 m");
  if (d.max_count < 1 || d.max_count > kMaxCountLimit)
    fail("max_count", d.max_count, "an integer in [1, 65535]");
  if (!(d.overhang_clearance > 0))
    fail("overhang_clearance", d.overhang_clearance, "a value > 0 m");
  if (d.overhang_window < 0 || d.overhang_window > kMaxOverhangWindow)
    fail("overhang_window", d.overhang_window, "an integer in [0, 10] cells");
  const double cells = std::round(d.width / d.resolution) * std::round(d.height / d.resolution);
  if (cells > kMaxMapCells) {
    char expected[160];
    std::snprintf(expected, sizeof expected,
                  "a resolution that keeps the %g x %g m window within %.0f cells (it has %.0f)",
                  d.width, d.height, kMaxMapCells, cells);
    fail("resolution", d.resolution, expected);
  }
}

double exploredCells(const Eigen::AlignedBox2d& box, double resolution) {
  if (box.isEmpty()) return 0.0;
  const double cols =
      std::ceil(box.max().x() / resolution) - std::floor(box.min().x() / resolution);
  const double rows =
      std::ceil(box.max().y() / resolution) - std::floor(box.min().y() / resolution);
  return cols * rows;
}

ElevationMap::ElevationMap(const ElevationMapDef& def, const Eigen::Vector2d& center,
                           const Eigen::AlignedBox2d& explored_box)
    : def_(def) {
  validate(def_, "elevation_map");
  cols_ = static_cast<int>(std::lround(def_.width / def_.resolution));
  rows_ = static_cast<int>(std::lround(def_.height / def_.resolution));
  const size_t cells = static_cast<size_t>(cols_) * rows_;
  z_.assign(cells, kUnknown);
  n_.assign(cells, 0);
  scan_max_.assign(cells, kNoPoint);
  scan_min_.assign(cells, kNoLow);
  band_.assign(cells, kNoLow);
  if (const double mask = exploredCells(explored_box, def_.resolution); mask > kMaxExploredCells) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "elevation_map: explored mask of %g cells; expected at most %g",
                  mask, kMaxExploredCells);
    throw InputError(msg);
  }
  if (!explored_box.isEmpty()) {
    explored_cell0_ = {floorToInt(explored_box.min().x() / def_.resolution),
                       floorToInt(explored_box.min().y() / def_.resolution)};
    explored_cols_ =
        static_cast<int>(std::ceil(explored_box.max().x() / def_.resolution)) - explored_cell0_.x();
    explored_rows_ =
        static_cast<int>(std::ceil(explored_box.max().y() / def_.resolution)) - explored_cell0_.y();
    explored_.assign(static_cast<size_t>(explored_cols_) * explored_rows_, 0);
  }
  const Eigen::Vector2i cell{floorToInt(center.x() / def_.resolution) - cols_ / 2,
                             floorToInt(center.y() / def_.resolution) - rows_ / 2};
  origin_cell_ = cell;
  slot_x0_ = positiveMod(cell.x(), cols_);
  slot_y0_ = positiveMod(cell.y(), rows_);
}

double ElevationMap::heightAt(const Eigen::Vector2d& p) const {
  // the same arithmetic as MapView::heightAt, without virtual calls
  const Eigen::Vector2d q = (p - origin()) / resolution() - Eigen::Vector2d(0.5, 0.5);
  const int ix = floorToInt(q.x());
  const int iy = floorToInt(q.y());
  if (ix < 0 || iy < 0 || ix + 1 >= cols_ || iy + 1 >= rows_)
    return std::numeric_limits<double>::quiet_NaN();
  const double fx = q.x() - ix, fy = q.y() - iy;
  const double h00 = z_[slot(ix, iy)], h10 = z_[slot(ix + 1, iy)];
  const double h01 = z_[slot(ix, iy + 1)], h11 = z_[slot(ix + 1, iy + 1)];
  const double h0 = h00 + (h10 - h00) * fx;
  const double h1 = h01 + (h11 - h01) * fx;
  return h0 + (h1 - h0) * fy;
}

void ElevationMap::sampleSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int n,
                                 double* out) const {
  for (int i = 0; i <= n; ++i) {
    const double t = n == 0 ? 0.0 : static_cast<double>(i) / n;
    out[i] = ElevationMap::heightAt(a + t * (b - a));
  }
}

void ElevationMap::move(const Eigen::Vector2d& center) {
  setOriginCell({floorToInt(center.x() / def_.resolution) - cols_ / 2,
                 floorToInt(center.y() / def_.resolution) - rows_ / 2});
}

void ElevationMap::setOriginCell(const Eigen::Vector2i& cell) {
  const Eigen::Vector2i shift = cell - origin_cell_;
  if (std::abs(shift.x()) >= cols_ || std::abs(shift.y()) >= rows_) {
    clear();
  } else {
    // global columns / rows entering the window reuse the slots of those leaving it
    const int x_lo = shift.x() > 0 ? origin_cell_.x() + cols_ : cell.x();
    for (int g = x_lo; g < x_lo + std::abs(shift.x()); ++g) clearSlotColumn(positiveMod(g, cols_));
    const int y_lo = shift.y() > 0 ? origin_cell_.y() + rows_ : cell.y();
    for (int g = y_lo; g < y_lo + std::abs(shift.y()); ++g) clearSlotRow(positiveMod(g, rows_));
  }
  origin_cell_ = cell;
  slot_x0_ = positiveMod(cell.x(), cols_);
  slot_y0_ = positiveMod(cell.y(), rows_);
}

void ElevationMap::clearSlotColumn(int sx) {
  for (int sy = 0; sy < rows_; ++sy) {
    const size_t s = static_cast<size_t>(sy) * cols_ + sx;
    z_[s] = kUnknown;
    n_[s] = 0;
  }
}

void ElevationMap::clearSlotRow(int sy) {
  const size_t s0 = static_cast<size_t>(sy) * cols_;
  std::fill(z_.begin() + s0, z_.begin() + s0 + cols_, kUnknown);
  std::fill(n_.begin() + s0, n_.begin() + s0 + cols_, uint16_t{0});
}

void ElevationMap::clear() {
  std::fill(z_.begin(), z_.end(), kUnknown);
  std::fill(n_.begin(), n_.end(), uint16_t{0});
}

void ElevationMap::integrate(std::span<const Eigen::Vector3f> points,
                             std::span<const float> free_under) {
  if (!free_under.empty() && free_under.size() != points.size())
    throw std::invalid_argument("ElevationMap::integrate: free_under needs one value per point");
  const Eigen::Vector2d o = origin();
  const double res = def_.resolution;
  // the cell's slot, or -1 outside the window (the same cell rule as MapView::cellOf)
  auto slotOf = [&](const Eigen::Vector3f& p) -> long {
    const int ix = floorToInt((p.x() - o.x()) / res), iy = floorToInt((p.y() - o.y()) / res);
    if (ix < 0 || iy < 0 || ix >= cols_ || iy >= rows_) return -1;
    return static_cast<long>(slot(ix, iy));
  };
  // pass 1: the explored mask and the lowest point of this scan per cell (or the lowest free
  // space the scan saw over it)
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!explored_.empty()) {
      const int ex = floorToInt(p.x() / res) - explored_cell0_.x();
      const int ey = floorToInt(p.y() / res) - explored_cell0_.y();
      if (ex >= 0 && ey >= 0 && ex < explored_cols_ && ey < explored_rows_)
        explored_[static_cast<size_t>(ey) * explored_cols_ + ex] = 1;
    }
    const long s = slotOf(p);
    if (s < 0) continue;
    if (scan_min_[s] == kNoLow) touched_.push_back(static_cast<uint32_t>(s));
    scan_min_[s] = std::min(scan_min_[s], p.z());
    if (!free_under.empty()) scan_min_[s] = std::min(scan_min_[s], free_under[i]);
  }
  // the overhang band of each touched cell: the local ground (lowest return of this scan or
  // height of the map in the window) plus the clearance
  const bool banded = std::isfinite(def_.overhang_clearance);
  if (banded) {
    const int w = def_.overhang_window;
    for (uint32_t s : touched_) {
      // the logical cell of slot s, and its logical neighbours inside the window
      const int ix = positiveMod(static_cast<int>(s % cols_) - slot_x0_, cols_);
      const int iy = positiveMod(static_cast<int>(s / cols_) - slot_y0_, rows_);
      float ground = kNoLow;
      for (int ny = std::max(iy - w, 0); ny <= std::min(iy + w, rows_ - 1); ++ny)
        for (int nx = std::max(ix - w, 0); nx <= std::min(ix + w, cols_ - 1); ++nx) {
          const size_t ns = slot(nx, ny);
          ground = std::min(ground, scan_min_[ns]);
          if (n_[ns] > 0) ground = std::min(ground, z_[ns]);
        }
      band_[s] = ground + static_cast<float>(def_.overhang_clearance);
    }
  }
  // pass 2: the highest point of this scan per cell, under the band
  for (const Eigen::Vector3f& p : points) {
    const long s = slotOf(p);
    if (s < 0) continue;
    if (banded && p.z() > band_[s]) continue;
    scan_max_[s] = std::max(scan_max_[s], p.z());
  }
  // fuse each touched cell's per-scan height into its running mean
  const float gate = static_cast<float>(def_.fusion_gate);
  for (uint32_t s : touched_) {
    const float h = scan_max_[s];
    const float band = band_[s];
    scan_max_[s] = kNoPoint;
    scan_min_[s] = kNoLow;
    band_[s] = kNoLow;
    float& z = z_[s];
    uint16_t& n = n_[s];
    if (h == kNoPoint) {  // every return of this cell was above the band
      if (n > 0 && banded && z > band) z = kUnknown, n = 0;  // and so is what it held: forget it
      continue;
    }
    if (n == 0 || h > z + gate || (banded && z > band)) {
      z = h;  // unknown, something taller, or an overhang read from afar
      n = 1;
    } else if (h >= z - gate) {
      z += (h - z) / static_cast<float>(n + 1);
      n = static_cast<uint16_t>(std::min(n + 1, def_.max_count));
    }
  }
  touched_.clear();
}

int ElevationMap::count(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= cols_ || iy >= rows_) return 0;
  return n_[slot(ix, iy)];
}

int ElevationMap::knownCells() const {
  return static_cast<int>(std::count_if(n_.begin(), n_.end(), [](uint16_t n) { return n > 0; }));
}

double ElevationMap::exploredFraction() const {
  if (explored_.empty()) return 0.0;
  const auto hits = std::count(explored_.begin(), explored_.end(), uint8_t{1});
  return static_cast<double>(hits) / static_cast<double>(explored_.size());
}

uint64_t ElevationMap::hash() const {
  Fnv1a h;
  h.value(origin_cell_.x());
  h.value(origin_cell_.y());
  h.value(cols_);
  h.value(rows_);
  for (int iy = 0; iy < rows_; ++iy)
    for (int ix = 0; ix < cols_; ++ix) {
      h.value(z_[slot(ix, iy)]);
      h.value(n_[slot(ix, iy)]);
    }
  h.bytes(explored_.data(), explored_.size());
  return h.digest();
}

}  // namespace hapsim::engine
