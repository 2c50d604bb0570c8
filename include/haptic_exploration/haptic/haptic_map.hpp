#pragma once
// The haptic model of Sec. 4.2: per-cell fused force (eq. 9) from bumper readings, and the
// ground-truth traversability p_haptic of eq. (2).
//
// Bumper frame (`bumper_link`): x forward (the pushing direction), y left, z up, origin at the
// centre of the bumper's front edge. A reading belongs to every grid cell the front edge covers:
// the segment from -bumper_width/2 to +bumper_width/2 along the bumper's y axis through its
// origin, projected onto the map's x-y plane (cell (i, j) covers [i, i+1) x [j, j+1) cell sizes,
// as CellIndex documents).

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/haptic/kalman_force_fuser.hpp"

namespace haptic_exploration {

/// Largest force a reading may state [N]. The bumper's calibration tops out at tens of newtons
/// (Table 4); a force near the double range (1e308) would overflow eq. (9)'s weighted sum to
/// Inf, a cell the haptic file could not hold.
constexpr double kMaxHapticForce_N = 1e4;

struct HapticMapParams {
  double cell_size_m = 0.05;         ///< d_nu (Table 3); must equal the elevation map's
  double bumper_width_m = 0.30;      ///< front-edge width (r_hist = half of it, Table 3)
  double traversable_force_N = 2.0;  ///< F_trav of eq. (2) (Table 3)
  KalmanForceFuserParams fuser;      ///< eq. (9) variances (Table 3)
  /// Empty if valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of HapticMapParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, HapticMapParams& p) {
  v("cell_size_m", p.cell_size_m);
  v("bumper_width_m", p.bumper_width_m);
  v("traversable_force_N", p.traversable_force_N);
  visitNamespace(v, "fuser", p.fuser);
}

/// The haptic state of one cell.
struct HapticCell {
  double force_N = 0.0;            ///< fused force F_k [N], eq. (9)
  double variance = 0.0;           ///< sigma_k^2 [N^2]
  std::uint32_t measurements = 0;  ///< k
  double last_stamp_s = 0.0;       ///< time of the latest reading [s]
};

class HapticMap {
 public:
  /// Representable cells: |x|, |y| < kIndexLimit, as ElevationMap::kIndexLimit (at 0.05 m
  /// cells, +-52 km). A reading beyond (an odometry glitch) is refused, not cast to int.
  static constexpr int kIndexLimit = 1 << 20;

  /// @throw std::invalid_argument if params.validate() fails.
  explicit HapticMap(HapticMapParams params = {});

  /// Fuses one calibrated bumper reading (force_N, e.g. BumperCalibration::force) into every
  /// cell under the bumper's front edge; returns the number of cells updated. A reading without
  /// a pose cannot be placed: the caller must drop it. Costs ~1 us (7 cells at defaults).
  /// @throw std::invalid_argument if the pose or stamp is not finite, force_N is NaN, negative
  ///        or above kMaxHapticForce_N, or the bumper's edge lies outside the representable
  ///        cells (kIndexLimit).
  std::size_t addReading(const Eigen::Isometry3d& T_map_bumper, double force_N, double stamp_s);

  /// Fuses a reading into one cell (for replay/tests); same throws as addReading.
  void addCellReading(CellIndex cell, double force_N, double stamp_s);

  /// The cells under the front edge of a bumper at T_map_bumper, in order along +y.
  /// @throw std::invalid_argument if the pose is not finite or the edge lies outside the
  ///        representable cells.
  std::vector<CellIndex> bumperCells(const Eigen::Isometry3d& T_map_bumper) const;

  /// The cell containing map point (x, y) [m].
  /// @throw std::invalid_argument if the point is not finite or its cell not representable.
  CellIndex cellAt(double x_m, double y_m) const;

  /// The cell's haptic state, or nullptr if it was never touched.
  const HapticCell* find(CellIndex cell) const;

  /// p_haptic of eq. (2): true if the fused force <= F_trav, false if above, nullopt if no
  /// haptic measurement.
  std::optional<bool> traversable(CellIndex cell) const;

  /// f(CellIndex, const HapticCell&) for every touched cell (unspecified order).
  template <class F>
  void forEachCell(F&& f) const {
    for (const auto& kv : cells_) f(kv.first, kv.second.cell);
  }

  /// Every touched cell (unspecified order), e.g. to rebuild a ForcePredictor's training set.
  std::vector<CellIndex> cells() const {
    std::vector<CellIndex> out;
    out.reserve(cells_.size());
    for (const auto& kv : cells_) out.push_back(kv.first);
    return out;
  }
  std::size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  void clear();

  /// Cells whose fused force changed (or appeared) since the last call, each once, in the order
  /// of their first change; clears the list. Drives ForcePredictor's incremental update.
  std::vector<CellIndex> takeChangedCells();
  bool hasChangedCells() const { return !changed_.empty(); }

  /// Plain-text round trip (full double precision): a header line `haptic_map 1 <cell_size_m>
  /// <count>`, then one line per cell `x y force_N variance measurements last_stamp_s`. load
  /// reads exactly those lines (the stream may go on: the terrain state appends its training
  /// set) and throws std::invalid_argument naming the line on malformed input: a bad header, a
  /// negative count, a missing, short or over-long cell line, a duplicate cell, or a value
  /// outside what addReading() can produce (force not in [0, kMaxHapticForce_N], variance not
  /// finite and > 0, no measurement, stamp not finite).
  void save(std::ostream& out) const;
  static HapticMap load(std::istream& in, HapticMapParams params = {});
  /// A haptic file as the haptic fuser's ~save writes it: load() of the whole file, which must
  /// end after its cells (blank lines aside). @throw std::invalid_argument "<path>: <problem>"
  /// for a missing or unreadable file, a directory, an empty file, anything load() refuses, or
  /// content after the last cell.
  static HapticMap loadFile(const std::string& path, HapticMapParams params = {});

  /// Changes F_trav of eq. (2) at run time; the fused cells stay. @throw std::invalid_argument
  /// naming the field (nothing changed) if it is negative or not finite.
  void setTraversableForce(double traversable_force_N);

  const HapticMapParams& params() const { return params_; }

 private:
  struct Entry {
    HapticCell cell;
    bool changed = false;
  };
  void fuseInto(CellIndex cell, double force_N, double stamp_s);
  static void checkReading(double force_N, double stamp_s);

  HapticMapParams params_;
  KalmanForceFuser fuser_;
  std::unordered_map<CellIndex, Entry, CellIndexHash> cells_;
  std::vector<CellIndex> changed_;
  mutable std::vector<CellIndex> scratch_;
};

}  // namespace haptic_exploration
