#pragma once
// Which haptic cells teach the force predictor, and what they teach it: the training set of
// eq. (11),
//
//   P <- learn({(A(nu), F(nu))}_nu),  nu an observed, potentially untraversable cell that
//                                     carries a fused haptic force F(nu) (eq. 9),
//
// and the cell set whose force eq. (12) predicts and whose entropy eq. (13) rates. One place
// decides both, for the explorer's TerrainModel and for the standalone force_learner node, so
// the two learn the same predictor from the same map and haptic cells:
//   - a cell trains iff it is an apparent obstacle, p_geom(nu) = 0 (eq. 5-6), that is not a
//     depression (depressionLayer below), carries a fused force and has a descriptor;
//   - its descriptor A(nu) is A^AB (eq. 10) of the tallest observed cell of its 3x3
//     neighbourhood (the obstacle's body), or A^hist (Sec. 5.3) of the disc around it;
//   - its target is min(F(nu), max_training_force_N): the training-force clamp;
//   - the predicted set is every apparent obstacle that is not a depression and has a
//     descriptor, in row-major (CellIndex) order.
//
// The inputs are dense layers over one window, the form both the TerrainModel (its
// TerrainLayers) and a node receiving map tiles hold; the window's extent does not matter as
// long as it covers the observed cells.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/learning/appearance_descriptor.hpp"
#include "haptic_exploration/learning/force_predictor.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"

namespace haptic_exploration {

/// Default training-force clamp [N]. Table 4's last measured row is 0.79 N m -> 6.34 N; above
/// it the calibration climbs towards its "limit value" of 1e5 N at 10 N m, which says "more than
/// the sensor was calibrated for", not how much. A rigid wall read at the legs' traction limit
/// would otherwise teach the GP thousands of newtons, and with the prior mean at the training
/// mean (Table 5) even a fabric's own samples would then predict untraversable. The haptic map
/// (eq. 2) keeps the real fused force; only the GP target is clamped.
inline constexpr double kDefaultMaxTrainingForceN = 6.34;

/// The dense layers the training reads, all over the same window (same origin and size).
struct TrainingMapView {
  const GridLayer<float>& elevation;          ///< fused heights [m], NaN = unobserved
  const GridLayer<Rgb8>& color;               ///< top-surface colours (read where observed)
  const GridLayer<std::int8_t>& geometric;    ///< p_geom of eq. (5-6) (kGeomObstacle = 0)
  const GridLayer<std::uint8_t>& depression;  ///< depressionLayer(elevation, geometric, t_trav)
};

/// One haptic cell: its fused force F_k(nu) of eq. (9) [N].
struct HapticSample {
  CellIndex cell{};
  double force_N = 0.0;
};

/// The depression layer: 1 for a p_geom = 0 cell whose body (the tallest observed cell of its
/// 3x3 neighbourhood) rises less than t_trav / 2 above the lowest ground cell of its 5x5
/// neighbourhood, as at a hole or a drop-off: nothing there can be pushed, so it is neither
/// learned nor predicted. Ground is groundLayer(geometric, min_ground_cells): the floor the robot
/// walks on, not the flat top of an obstacle (a curtain's hem seen from above, a box), which
/// compared with itself would make the cells around it a hole. A p_geom = 0 cell with no ground
/// cell in its 5x5 neighbourhood (inside a thick wall, on an obstacle's top) has no reference and
/// is not a depression. Cells outside the window count as unobserved. `max_step_height_m` is the
/// t_trav that `geometric` was computed with.
/// @throw std::invalid_argument naming `geometric` if the two layers' windows differ,
///        `max_step_height_m` if it is not finite and > 0, or `min_ground_cells` if it is < 1.
GridLayer<std::uint8_t> depressionLayer(const GridLayer<float>& elevation,
                                        const GridLayer<std::int8_t>& geometric,
                                        double max_step_height_m,
                                        int min_ground_cells = kMinGroundCells);
/// The same with the ground layer given (groundLayer(geometric, ...)), for a caller that keeps
/// it. @throw std::invalid_argument naming `geometric` or `ground` if the windows differ, or
///        `max_step_height_m` if it is not finite and > 0.
GridLayer<std::uint8_t> depressionLayer(const GridLayer<float>& elevation,
                                        const GridLayer<std::int8_t>& geometric,
                                        const GridLayer<std::uint8_t>& ground,
                                        double max_step_height_m);

struct TrainingSetParams {
  DescriptorKind descriptor = DescriptorKind::kAb;  ///< = the predictor's descriptor
  HistogramDescriptorParams histogram{};            ///< A^hist disc (descriptor kHistogram)
  /// GP targets above this are learned as this value [N] (see kDefaultMaxTrainingForceN).
  double max_training_force_N = kDefaultMaxTrainingForceN;
  /// Empty if valid, else a message naming the bad field.
  std::string validate() const;
};

class TrainingSet {
 public:
  /// @throw std::invalid_argument naming the bad field of `params`.
  explicit TrainingSet(TrainingSetParams params = {});

  /// True if `cell` is an apparent obstacle, p_geom = 0, and not a depression: the cells that
  /// train (with a haptic force) and whose force is predicted (without).
  /// @throw std::invalid_argument naming the layer if the view's windows differ.
  bool isApparentObstacle(const TrainingMapView& map, CellIndex cell) const;

  /// A(nu) of an apparent obstacle: A^AB (eq. 10) of the tallest observed cell of the 3x3
  /// neighbourhood (the first in row-major order on a tie). eq. (5) marks both sides of a step,
  /// the floor cell next to a wall as well as the wall; taking the body's colour keeps every
  /// floor cell bordering a wall from teaching the GP that "floor colour" is rigid (and the
  /// floor in front of a curtain from inheriting it). A^hist: the histogram of the observed
  /// cells of the r_hist disc around the cell. nullopt if nothing there is observed.
  /// @throw std::invalid_argument naming the layer if the view's windows differ.
  std::optional<Eigen::VectorXd> descriptor(const TrainingMapView& map, CellIndex cell) const;

  /// The GP target of a fused force: min(force_N, max_training_force_N).
  double target(double force_N) const;

  /// eq. (11): every haptic cell that is an apparent obstacle with a descriptor becomes a
  /// sample (descriptor, target(force)), in row-major (CellIndex) order. A cell already learnt
  /// is updated only when its target changed (its descriptor stays: a GP sample cannot move);
  /// a cell that is not (yet) an apparent obstacle is retried at the next call, since a
  /// neighbour seen later can make it one. Pass every haptic cell each time. Returns the number
  /// of samples added or updated.
  /// @throw std::invalid_argument naming `map` (windows differ), `haptic_cells` (a non-finite
  ///        or negative force, a cell twice) or `predictor` (another descriptor kind); then
  ///        nothing was trained. std::runtime_error if the GP factorisation fails (the samples
  ///        before the failing one are kept, in the predictor and here alike).
  std::size_t train(const TrainingMapView& map, const std::vector<HapticSample>& haptic_cells,
                    ForcePredictor& predictor);

  /// The cells eq. (12-13) predicts: every apparent obstacle with a descriptor, row-major.
  /// @throw std::invalid_argument naming the layer if the view's windows differ.
  std::vector<std::pair<CellIndex, Eigen::VectorXd>> obstacleCells(
      const TrainingMapView& map) const;

  /// One learning step on the whole map: train(map, haptic_cells, predictor), then
  /// predictor.setObstacleCells(obstacleCells(map)). Returns train()'s count.
  /// @throw as train().
  std::size_t update(const TrainingMapView& map, const std::vector<HapticSample>& haptic_cells,
                     ForcePredictor& predictor);

  /// Takes the learnt cells and targets from a predictor rebuilt elsewhere (a loaded state), so
  /// that the next train() updates only cells whose target differs from the saved one.
  void restore(const ForcePredictor& predictor);
  /// Forgets every learnt cell (with a fresh predictor).
  void clear() { learnt_.clear(); }
  /// Number of learnt cells.
  std::size_t size() const { return learnt_.size(); }
  const TrainingSetParams& params() const { return params_; }
  /// The cell offsets of the r_hist disc an A^hist descriptor is computed from.
  const std::vector<CellIndex>& histogramDisc() const { return disc_; }

 private:
  std::optional<Eigen::VectorXd> descriptorOf(const TrainingMapView& map, CellIndex cell) const;

  TrainingSetParams params_;
  std::vector<CellIndex> disc_;                                  // A^hist disc offsets
  std::unordered_map<CellIndex, double, CellIndexHash> learnt_;  // cell -> target learnt
};

}  // namespace haptic_exploration
