#pragma once
// ElevationMap: the robot-centric 2.5D height grid the planner lives on (docs/sensing.md).
//
// - A W x H m window of square cells on a fixed world lattice (cell (gx, gy) covers
//   [gx, gx + 1) x [gy, gy + 1) times the resolution), stored as a circular buffer in the spirit
//   of grid_map: global cell (gx, gy) always lives in slot (gx mod cols, gy mod rows), so move()
//   only changes the window origin and clears the slots of cells that come into view. Cells that
//   stay keep their values bit for bit; cells that leave are forgotten; new cells are unknown.
// - Fusion, per scan then across scans: a scan's points are binned into cells and each cell takes
//   the highest point of the scan (so a trunk or rock shows as a tall cell). That per-scan height
//   h is fused into the cell's height z with n scans behind it:
//     unknown cell        -> z = h, n = 1
//     h > z + fusion_gate -> z = h, n = 1      (something taller was seen: it wins at once)
//     h < z - fusion_gate -> ignored           (a lower return beside a thin obstacle)
//     otherwise           -> z += (h - z) / (n + 1), n += 1, n capped at max_count
//   i.e. a running mean of per-scan maxima, which averages range noise away.
//   Before binning, returns above the overhang band (ElevationMapDef::overhang_clearance over
//   the local ground) are dropped, and a cell whose height lies above the band of a scan that
//   sees lower returns in it takes the scan's height: it held an overhang seen from afar. The
//   local ground is the lowest return nearby, or lower still the lowest ray of the scan that
//   passed over the cell to return beyond it (the free space under a canopy's rim).
// - Also a global explored mask (cells with at least one return) over a fixed world box, for
//   metrics and pictures; the planner never reads it.
// Heights are world z (m); unknown is NaN.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/map_view.h"

namespace hapsim::engine {

/// Window size, resolution and fusion parameters.
struct ElevationMapDef {
  double width = 12.0;       // window extent along world x (m)
  double height = 12.0;      // window extent along world y (m)
  double resolution = 0.1;   // cell edge (m)
  double fusion_gate = 0.1;  // per-scan heights further than this from the cell's are not
                             // averaged in (m); keep it above 3 sigma of the range noise
  int max_count = 20;        // scans a cell's mean remembers (caps n, so it keeps adapting)
  // overhang band: returns more than this above the local ground are dropped (m; inf = off).
  // The local ground is the lowest of this scan's returns and of the map's heights within
  // overhang_window cells. A canopy or a ceiling is not ground the robot drives on, and a 2.5-D
  // map that keeps it sees a wall; a wall keeps a step of this height, which no edge climbs.
  // 0.8 m: the Scout with its LiDAR is 0.5 m tall.
  double overhang_clearance = 0.8;
  int overhang_window = 2;  // half width of the local-ground window (cells), 0-10
  // the local ground also lies below every ray that passed over a cell to return beyond it
  // (freeSpaceUnderReturns): a canopy's rim seen from afar, between the LiDAR's rings, has no
  // ground return near it, and held as a wall it puts hazards round every canopy
  bool overhang_rays = true;
  // the planner's view fills the LiDAR's blind zone only where no earlier pose was farther than
  // the blind radius from the cell (engine/map_fill.h BlindHistory): ground the robot could have
  // seen from afar and did not see is a shadow, such as a drop-off's far side below its rim.
  // false: the blind zone round every pose is filled
  bool blind_fill_start_only = true;
};

/// The window holds at most this many cells (width / resolution x height / resolution): the map
/// and the planner's view of it are worked over on every scan (2000 x 2000, 200 m at 0.1 m).
inline constexpr double kMaxMapCells = 4e6;
/// The explored mask (one byte per cell at the map's resolution over the terrain's extent, also
/// copied into the run's record) holds at most this many cells: 1 km square at 0.1 m.
inline constexpr double kMaxExploredCells = 1e8;

/// Throws InputError naming `where` and the first invalid field (the window's cell count too).
void validate(const ElevationMapDef& def, const std::string& where);

/// Cells of the explored mask over `box` (world xy, m) at `resolution` (m), as ElevationMap
/// allocates them; 0 for an empty box.
double exploredCells(const Eigen::AlignedBox2d& box, double resolution);

class ElevationMap final : public MapView {
 public:
  /// An all-unknown window centred on `center` (world xy, m). The explored mask covers
  /// `explored_box` (world xy, m; empty box: no mask).
  ElevationMap(const ElevationMapDef& def, const Eigen::Vector2d& center,
               const Eigen::AlignedBox2d& explored_box = Eigen::AlignedBox2d());

  // MapView
  double resolution() const override { return def_.resolution; }
  int cols() const override { return cols_; }
  int rows() const override { return rows_; }
  Eigen::Vector2d origin() const override { return origin_cell_.cast<double>() * def_.resolution; }
  float height(int ix, int iy) const override {
    if (ix < 0 || iy < 0 || ix >= cols_ || iy >= rows_) return kUnknown;
    return z_[slot(ix, iy)];
  }
  double heightAt(const Eigen::Vector2d& p) const override;
  void sampleSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int n,
                     double* out) const override;

  /// Re-centres the window on `center` (world xy, m), snapped to whole cells.
  void move(const Eigen::Vector2d& center);
  /// Fuses one scan's world-frame points (the rule in the file comment). Points outside the
  /// window only mark the explored mask. `free_under` (empty, or one per point: the lowest height
  /// at which the scan saw free space over the point, freeSpaceUnderReturns) bounds the local
  /// ground of the point's cell from above, so a return that hangs over free space is held to the
  /// overhang band even where no ground return lies near it.
  void integrate(std::span<const Eigen::Vector3f> points, std::span<const float> free_under = {});
  /// Forgets every cell of the window (the explored mask stays).
  void clear();

  /// Scans fused into a cell (0 = unknown; capped at max_count).
  int count(int ix, int iy) const;
  /// Known cells in the window.
  int knownCells() const;

  /// The explored mask: cells of `explored_box` at the map's resolution, row-major from its
  /// lower-left corner; 1 where any return landed.
  const std::vector<uint8_t>& explored() const { return explored_; }
  int exploredCols() const { return explored_cols_; }
  int exploredRows() const { return explored_rows_; }
  /// World xy (m) of the lower-left corner of the explored mask's cell (0, 0).
  Eigen::Vector2d exploredOrigin() const {
    return explored_cell0_.cast<double>() * def_.resolution;
  }
  /// Share of the explored mask's cells that are explored (0..1).
  double exploredFraction() const;

  /// FNV-1a of the window (origin, heights and counts in logical order) and the explored mask.
  uint64_t hash() const;

  const ElevationMapDef& def() const { return def_; }

  static constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

 private:
  // storage slot of logical cell (ix, iy), both inside the window
  size_t slot(int ix, int iy) const {
    int sx = ix + slot_x0_, sy = iy + slot_y0_;
    if (sx >= cols_) sx -= cols_;
    if (sy >= rows_) sy -= rows_;
    return static_cast<size_t>(sy) * cols_ + sx;
  }
  void setOriginCell(const Eigen::Vector2i& cell);
  void clearSlotColumn(int sx);
  void clearSlotRow(int sy);

  ElevationMapDef def_;
  int cols_ = 0, rows_ = 0;
  Eigen::Vector2i origin_cell_{0, 0};  // global cell of logical (0, 0)
  int slot_x0_ = 0, slot_y0_ = 0;      // slot of logical (0, 0): origin_cell_ mod (cols, rows)
  std::vector<float> z_;               // fused height per slot (m), NaN unknown
  std::vector<uint16_t> n_;            // scans fused per slot

  // per-scan scratch: highest and lowest point per slot and the slots touched
  std::vector<float> scan_max_;
  std::vector<float> scan_min_;
  std::vector<float> band_;  // per touched slot: the overhang band's top (m)
  std::vector<uint32_t> touched_;

  Eigen::Vector2i explored_cell0_{0, 0};  // global cell of the mask's (0, 0)
  int explored_cols_ = 0, explored_rows_ = 0;
  std::vector<uint8_t> explored_;
};

}  // namespace hapsim::engine
