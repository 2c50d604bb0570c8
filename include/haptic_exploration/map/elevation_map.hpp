#pragma once
// The coloured 2.5D elevation map M_2.5D of Sec. 4.1 (Fig. 3a): a sparse quadtree of 5 cm cells
// (Table 3: d_nu = 0.05 m), each holding the fused height of the top surface, its variance, the
// running-mean colour of that surface, an observation count and the last update time.
//
// Integration per point: transform to the map frame, index the cell, fuse the height with a 1-D
// Kalman update whose measurement noise follows a D435-class stereo model, behind a Mahalanobis
// outlier gate. Free-space carving through an OctoMap ColorOcTree (behind a pimpl: OctoMap stays
// out of this header) lowers cells whose column is later seen empty (a curtain that swung away).

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/map/colored_point_cloud.hpp"
#include "haptic_exploration/map/quadtree.hpp"

namespace haptic_exploration {

/// Parameters of ElevationMap; defaults follow Table 3 where the paper gives a value.
struct ElevationMapParams {
  /// d_nu, edge of a square cell [m] (Table 3).
  double cell_size_m = 0.05;
  /// Points closer to the sensor than this are dropped [m] (D435 minimum depth ~0.1-0.2 m).
  double min_range_m = 0.15;
  /// Points farther than this from the sensor are dropped [m] (useful D435 range; the paper's
  /// delta_sensor = 2 m of Table 3 is the information-gain horizon, a separate parameter).
  double max_range_m = 4.0;
  /// The map's extent bound [m]: the bounding box of its cells never spans more than this on
  /// either axis, so that the dense layers built over it (TerrainModel) stay bounded (100 m at
  /// 0.05 m: 2000 x 2000 cells). integrate() refuses a cloud whose reach (the sensor's position
  /// +- max_range_m) would widen the box beyond it, e.g. after an odometry jump of hundreds of
  /// metres; load() refuses a map file whose cells span more.
  double max_extent_m = 100.0;

  /// Height noise sigma(r) = noise_sigma_base_m + noise_sigma_range2_per_m * r^2, r the Euclidean
  /// range of the point [m]. Stereo depth error grows with r^2: Intel's RMS model
  /// (Grunnet-Jepsen et al., "Tuning depth cameras for best performance", Intel 2019):
  /// RMS = r^2 * subpixel / (focal_px * baseline) = r^2 * 0.08 / (337 px * 0.050 m) = 0.0047 r^2
  /// for a D435 at 640x480 (87 deg HFOV); rounded up to 0.005 and given a 1 mm floor.
  double noise_sigma_base_m = 0.001;
  double noise_sigma_range2_per_m = 0.005;
  /// Depth edges (DepthEdgeFilter, map/depth_edge_filter.hpp): a pixel of a depth image or an
  /// organised cloud that jumps or bends by more than this many of its own noise sigmas against
  /// its neighbours is removed before integrate (flying pixels, stereo mismatches). The
  /// depth-image inputs apply it (camera_input, the mission tool); integrate itself receives
  /// unorganised points and does not. 0 disables.
  double depth_edge_sigmas = 4.0;
  /// Floor of a cell's fused variance [m^2], so a long-observed cell can still follow change.
  double min_variance_m2 = 1e-6;
  /// Outlier gate: a measurement z is fused only if (z - h)^2 <= gate^2 * (var_cell + var_z).
  double outlier_gate_sigmas = 3.0;
  /// A measurement above the gate (a spike, or a genuinely new taller object) is rejected but
  /// multiplies the cell variance by this factor: one spike barely widens the gate, a run of
  /// consecutive ones (~4-5 from a settled cell) opens it, and the new top is then fused with a
  /// gain near 1 (the cell is effectively reset). A fused measurement in between shrinks the
  /// variance again, so only *consecutive* rejections count. Measurements below the gate are side
  /// faces or floor seen past an edge of the top surface and are ignored (carving lowers cells).
  double rejection_variance_growth = 10.0;
  /// Top surface of vertical faces: within one cloud, a point more than this many of its own
  /// noise sigmas (plus a cell's worth of slope, see integrate) below the highest point of its
  /// cell in that cloud is a side face and is not fused. A camera 0.25 m above the floor sees
  /// the faces of walls and curtains from below; without this their lower points pull the
  /// fused height down frame after frame, and a 0.6 m curtain ends up a 0.15 m "step" that the
  /// information gain sees over. 0 disables.
  double top_band_sigmas = 3.0;
  /// Colour: running mean over the first 1/color_min_weight fused points, then an exponential
  /// moving average with this weight (8-bit storage: the rounding error stays <= 0.5/weight
  /// levels).
  double color_min_weight = 1.0 / 16.0;

  /// Free-space carving through an octomap::ColorOcTree (see ElevationMap::integrate).
  bool carving_enabled = true;
  /// Carve with every n-th non-empty cloud (1 = every cloud). At 2 Hz mapping (Table 2) 5 means
  /// the free-space view is refreshed every 2.5 s, enough for a curtain that swung away.
  int carving_every_n_clouds = 5;
  /// OctoMap voxel edge [m]; coarser than d_nu because only "is this column empty" is asked.
  double carving_resolution_m = 0.1;
  /// Cast one ray per this many points (a VGA cloud has 300k: 1/31 leaves ~10k rays, still
  /// several per 0.1 m voxel face within 4 m). Prime, so that in an organised cloud the sampled
  /// columns shift from row to row instead of forming vertical lines. OctoMap's ray casting is
  /// ~75% of a carving cloud's cost, so this and carving_every_n_clouds set the carving budget.
  int carving_ray_stride = 31;
  /// A free voxel lowers a cell only if the voxel lies entirely below the stored height minus
  /// this margin [m], so noise on a surface at a voxel boundary cannot carve the surface itself.
  double carving_margin_m = 0.03;

  /// Empty if valid, else a message naming the first bad field.
  std::string validate() const;
};

/// The config keys of ElevationMapParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, ElevationMapParams& p) {
  v("cell_size_m", p.cell_size_m);
  v("min_range_m", p.min_range_m);
  v("max_range_m", p.max_range_m);
  v("max_extent_m", p.max_extent_m);
  v("noise_sigma_base_m", p.noise_sigma_base_m);
  v("noise_sigma_range2_per_m", p.noise_sigma_range2_per_m);
  v("depth_edge_sigmas", p.depth_edge_sigmas);
  v("min_variance_m2", p.min_variance_m2);
  v("outlier_gate_sigmas", p.outlier_gate_sigmas);
  v("rejection_variance_growth", p.rejection_variance_growth);
  v("top_band_sigmas", p.top_band_sigmas);
  v("color_min_weight", p.color_min_weight);
  v("carving_enabled", p.carving_enabled);
  v("carving_every_n_clouds", p.carving_every_n_clouds);
  v("carving_resolution_m", p.carving_resolution_m);
  v("carving_ray_stride", p.carving_ray_stride);
  v("carving_margin_m", p.carving_margin_m);
}

/// One observed cell: 16 bytes, so a full 8x8 tile costs ~16.3 bytes per cell.
struct ElevationCell {
  float height_m = 0.0f;     ///< fused height of the top surface in the map frame [m]
  float variance_m2 = 0.0f;  ///< variance of height_m [m^2]
  float last_update_s =
      0.0f;    ///< time of the last point, relative to ElevationMap::epochStamp() [s]
  Rgb8 color;  ///< running-mean colour of the top surface
  std::uint8_t observations = 0;  ///< fused measurements, saturating at 255
};
static_assert(sizeof(ElevationCell) == 16, "ElevationCell must stay 16 bytes (memory target)");

/// What one integrate() call did.
struct IntegrationStats {
  std::size_t points_used = 0;          ///< finite points within range that reached a cell
  std::size_t points_invalid = 0;       ///< NaN/Inf points, skipped
  std::size_t points_out_of_range = 0;  ///< outside [min_range_m, max_range_m] or the index range
  std::size_t points_gated = 0;         ///< of points_used, rejected by the outlier gate
  std::size_t cells_created = 0;        ///< cells observed for the first time
  std::size_t cells_updated = 0;        ///< distinct cells touched (incl. created), see below
  std::size_t cells_carved = 0;         ///< cells lowered by free-space carving
  bool carving_ran = false;             ///< whether this cloud was ray cast into the OctoMap
  /// Inclusive bounding box of every cell changed (fused, gated, created or carved); empty
  /// (min > max) when nothing changed. Downstream layers need recomputing only here (+1 ring).
  CellIndex changed_min{1, 1};
  CellIndex changed_max{0, 0};
  bool changed() const { return changed_min.x <= changed_max.x && changed_min.y <= changed_max.y; }
};

/// The coloured 2.5D elevation map. Frames: `map` (z up); clouds in the sensor frame.
class ElevationMap {
 public:
  using CellTree = Quadtree<ElevationCell, 3>;
  /// Cells with |x|, |y| < kIndexLimit are representable.
  static constexpr int kIndexLimit = CellTree::kIndexLimit;
  /// Version of the save() file format; load() rejects any other.
  static constexpr std::uint32_t kFileVersion = 1;

  /// @throw std::invalid_argument naming the bad field of params.
  explicit ElevationMap(ElevationMapParams params = {});
  ~ElevationMap();
  ElevationMap(const ElevationMap& other);
  ElevationMap& operator=(const ElevationMap& other);
  ElevationMap(ElevationMap&& other) noexcept;
  ElevationMap& operator=(ElevationMap&& other) noexcept;

  const ElevationMapParams& params() const { return params_; }

  /// Fuses one coloured cloud. T_map_sensor maps sensor-frame points into the map frame;
  /// cloud_sensor may contain NaN/Inf points (skipped, counted). An empty cloud is a no-op.
  /// Every carving_every_n_clouds-th non-empty cloud is first ray cast into the OctoMap, and
  /// every cell whose column holds a free voxel entirely below (height - carving_margin_m) is
  /// lowered to that voxel's bottom with variance >= carving_resolution_m^2, so the points of
  /// this cloud then settle it on the surface actually seen. cells_updated counts cells whose
  /// last update time was not yet stamp_s (a second call with the same stamp counts 0 for them).
  /// @throw std::invalid_argument if the pose or stamp_s is not finite, the sensor is more than
  ///        1e9 m above or below the map origin, stamp_s is farther from epochStamp() than
  ///        float's range (the cells' update times are float, so such a map would not load),
  ///        colors.size() differs from the number of points, or the cloud's reach would make
  ///        the map span more than max_extent_m.
  IntegrationStats integrate(const Eigen::Isometry3d& T_map_sensor,
                             const ColoredPointCloud& cloud_sensor, double stamp_s);

  /// Cell containing p_map (x, y in the map frame [m]).
  /// @throw std::invalid_argument if p_map is not finite or its index is not representable.
  CellIndex toIndex(const Eigen::Vector2d& p_map) const;
  /// As toIndex, returning false instead of throwing.
  bool tryToIndex(const Eigen::Vector2d& p_map, CellIndex& index) const;
  /// Centre of cell c in the map frame [m].
  Eigen::Vector2d cellCenter(CellIndex c) const;
  /// d_nu [m].
  double resolution() const { return params_.cell_size_m; }

  /// The observed cell c, or nullptr.
  const ElevationCell* find(CellIndex c) const { return cells_.find(c); }
  /// The observed cell containing p_map, or nullptr (also when p_map is outside the index range).
  const ElevationCell* find(const Eigen::Vector2d& p_map) const;
  /// f(CellIndex, const ElevationCell&) for every observed cell (deterministic order).
  template <class F>
  void forEachCell(F&& f) const {
    cells_.forEach(std::forward<F>(f));
  }
  /// f(CellIndex, const ElevationCell&) for the observed cells in the inclusive box [min, max].
  template <class F>
  void forEachCellInBox(CellIndex min, CellIndex max, F&& f) const {
    cells_.forEachInBox(min, max, std::forward<F>(f));
  }
  /// Inclusive bounding box of the observed cells; false (min, max untouched) if empty.
  bool bounds(CellIndex& min, CellIndex& max) const;
  std::size_t observedCells() const { return cells_.size(); }
  /// Bytes held by the 2.5D map (quadtree, tiles, bookkeeping), without the carving OctoMap.
  std::size_t memoryBytes() const;
  /// Bytes held by the carving OctoMap (0 when carving is disabled).
  std::size_t carvingMemoryBytes() const;
  /// Stamp of the first integrated cloud [s]; cell times are relative to it (a float keeps ms
  /// precision over a day this way, where absolute ROS stamps would round to minutes).
  double epochStamp() const { return epoch_s_; }
  /// Absolute stamp of a cell's last update [s].
  double lastUpdateStamp(const ElevationCell& cell) const { return epoch_s_ + cell.last_update_s; }
  /// Clouds integrated so far (non-empty ones).
  std::size_t cloudsIntegrated() const { return clouds_integrated_; }

  /// Dense heights [m] over the inclusive box [min, max]; NaN where unobserved.
  /// @throw std::invalid_argument if the box is empty, not representable or over 2^26 cells.
  GridLayer<float> elevationLayer(CellIndex min, CellIndex max) const;
  /// Dense colours over [min, max]; {0,0,0} where unobserved.
  GridLayer<Rgb8> colorLayer(CellIndex min, CellIndex max) const;
  /// Dense observed flags (1 observed, 0 not) over [min, max].
  GridLayer<std::uint8_t> observedLayer(CellIndex min, CellIndex max) const;
  /// Dense height variances [m^2] over [min, max]; NaN where unobserved.
  GridLayer<float> varianceLayer(CellIndex min, CellIndex max) const;

  /// Writes the cells (not the carving OctoMap) to a versioned, CRC32-checksummed little-endian
  /// binary file, atomically: a temporary file in the same directory, fsync, then rename.
  /// @throw std::runtime_error naming the path and the failing step.
  void save(const std::string& path) const;
  /// Replaces the cells by those in path (written by save()); the carving OctoMap is reset.
  /// On any problem (missing, truncated, bad magic, wrong version, checksum mismatch, other
  /// cell size, bad record, cells spanning more than max_extent_m) throws std::runtime_error
  /// naming it, leaving this map untouched.
  void load(const std::string& path);

  /// Forgets every cell, the epoch and the carving OctoMap.
  void clear();

 private:
  struct Carver;
  void carve(const Eigen::Matrix3f& R, const Eigen::Vector3f& t, const ColoredPointCloud& cloud,
             float t_rel, IntegrationStats& stats);
  void checkBox(CellIndex min, CellIndex max, const char* what) const;
  /// Throws std::invalid_argument unless a cloud from `sensor_map` keeps the map within
  /// max_extent_m.
  void requireWithinExtent(const Eigen::Vector3d& sensor_map) const;

  ElevationMapParams params_;
  CellTree cells_;
  CellIndex bounds_min_;
  CellIndex bounds_max_;
  bool has_bounds_ = false;
  double epoch_s_ = 0.0;
  bool has_epoch_ = false;
  std::size_t clouds_integrated_ = 0;
  std::unique_ptr<Carver> carver_;
  // integrate's per-cloud buffers, kept to avoid allocating per cloud: the per-cell highest z
  // and the per-point window keys and values (height, sigma, 1 / sigma^2).
  std::vector<float> top_scratch_;
  std::vector<std::int32_t> key_scratch_;
  std::vector<float> value_scratch_;
};

}  // namespace haptic_exploration
