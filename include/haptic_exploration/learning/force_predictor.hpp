#pragma once
// The learning module of Sec. 4.3: learns the force to pass through an obstacle from its
// appearance (eq. 11) and keeps the prediction (eq. 12), p_predict (eq. 2 on mu_F) and
// I_predict (eq. 13) of every apparent-obstacle cell fresh after every training change.
//
// The GP input is the appearance descriptor, snapped to a grid of `descriptor_quantum`, so all
// cells with the same snapped descriptor share one GP query: the work scales with the number of
// distinct descriptors (a few thousand), not with the map. The posterior of those queries is kept
// by IncrementalPosterior: one new haptic cell costs O(m n) for all m queries (a rank-one
// refresh), a re-fused force O(m n) too, a new obstacle descriptor O(n^2).
//
// Training cells whose descriptors snap to the same point are one GP sample: the mean of their
// forces with noise sigma_n^2 / k for k cells (GaussianProcess: exactly the posterior of k
// separate samples at that input). So n counts distinct trained descriptors, not touched
// cells: a long mission that keeps pushing the same grass adds readings, not samples, and the
// GP's memory (the n x n factor, the m x n posterior cache) stops growing when the map's
// appearance does. A cell joining a sample costs one rank-one modification of the factor and
// one pass over the cache, O(n^2 + m n), like a new sample.
//
// Typical wiring (one map update / one haptic burst):
//   predictor.updateObstacles(new_or_recoloured_obstacles, cells_no_longer_obstacles);
//   predictor.updateTraining(haptic_map.takeChangedCells(),
//       [&](CellIndex c) { return p_geom(c) == 0; },
//       [&](CellIndex c) -> std::optional<Eigen::VectorXd> { return descriptorOf(c); },
//       [&](CellIndex c) { return haptic_map.find(c)->force_N; });
//   predictor.forEachPrediction([&](CellIndex c, const ForcePrediction& p) { ... });

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/learning/gaussian_process.hpp"
#include "haptic_exploration/learning/incremental_posterior.hpp"

namespace haptic_exploration {

enum class DescriptorKind {
  kAb,         ///< A^AB, eq. (10): 2-D (abDescriptor)
  kHistogram,  ///< A^hist, Sec. 5.3: 8-D (histogramDescriptor)
};

struct ForcePredictorParams {
  DescriptorKind descriptor = DescriptorKind::kAb;  ///< which appearance descriptor feeds the GP
  /// sigma_n^2 = 0.1, sigma_exp = 1, l_exp = 1 (Table 3, simple features); use histogram()
  /// for l_exp = 0.4.
  GaussianProcessParams gp{};
  double traversable_force_N = 2.0;     ///< F_trav: p_predict = mu_F <= F_trav (eq. 2, Table 3)
  double entropy_threshold_nat = 0.26;  ///< I_thr (Table 3): below it a prediction is "known"
  /// Descriptor grid step [descriptor units]. Snapping moves an input by <= quantum/2 per
  /// dimension: 0.01 changes the kernel by < 10% even at l_exp = 0.4 in 8-D, while merging
  /// identical colours / histograms exactly.
  double descriptor_quantum = 0.01;

  /// Table 3 defaults for A^hist: l_exp = 0.4.
  static ForcePredictorParams histogram();
  int descriptorDim() const { return descriptor == DescriptorKind::kAb ? 2 : 8; }
  /// Empty if valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of ForcePredictorParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, ForcePredictorParams& p) {
  v.enumeration("descriptor", p.descriptor,
                {{"ab", DescriptorKind::kAb}, {"hist", DescriptorKind::kHistogram}});
  visitNamespace(v, "gp", p.gp);
  v("traversable_force_N", p.traversable_force_N);
  v("entropy_threshold_nat", p.entropy_threshold_nat);
  v("descriptor_quantum", p.descriptor_quantum);
}

/// What the learning module reports for one cell.
struct ForcePrediction {
  double mean_N = 0.0;        ///< mu_F [N] (haptic cells: the fused force)
  double variance = 0.0;      ///< sigma_F^2 [N^2], latent (haptic cells: 0)
  double entropy_nat = 0.0;   ///< I_predict, eq. (13) [nat] (haptic cells: -inf, "undefined")
  bool traversable = false;   ///< p_predict (haptic cells: p_haptic); false until learned()
  bool from_haptics = false;  ///< true if the cell carries haptic ground truth
};

class ForcePredictor {
 public:
  /// @throw std::invalid_argument if params.validate() fails.
  explicit ForcePredictor(ForcePredictorParams params = {});

  // ---- training: the haptic cells with p_geom = 0 (eq. 11) -----------------------------------
  /// Adds the cell to the training set (descriptor, force) or, if it already is a training cell,
  /// updates its force to the new fused force (the descriptor of a training cell is kept from
  /// its first call: a GP sample cannot move). A cell whose snapped descriptor is already
  /// trained joins that GP sample. Returns true if the cell is new.
  /// @throw std::invalid_argument on a wrong dimension / non-finite value;
  ///        std::runtime_error if the GP factorisation fails (the predictor is unchanged).
  bool addOrUpdateTraining(CellIndex cell, const Eigen::Ref<const Eigen::VectorXd>& descriptor,
                           double force_N);

  /// One cell of a haptic burst for the batch addOrUpdateTraining.
  struct TrainingUpdate {
    CellIndex cell{};
    Eigen::VectorXd descriptor;
    double force_N = 0.0;
  };
  /// Batch form (the cells of one haptic burst): the same predictor as addOrUpdateTraining on
  /// each update in order, to rounding, with one refresh of the kept predictions for the whole
  /// burst: the new samples go in as one rank-k update (IncrementalPosterior::addSamples, one
  /// pass over the posterior for all of them), the changed targets as one re-solve, the cells
  /// joining a trained descriptor as one rank-one modification per sample they join. Returns
  /// the number of new cells. @throw std::invalid_argument on a wrong dimension / non-finite
  /// value, std::runtime_error if the GP factorisation fails; in both cases the predictor is
  /// unchanged.
  std::size_t addOrUpdateTraining(const std::vector<TrainingUpdate>& updates);

  /// Feeds haptic cells (e.g. HapticMap::takeChangedCells()) into the training set:
  /// for each cell with is_obstacle(cell) (p_geom = 0) and a descriptor (descriptor_of(cell) ->
  /// std::optional<Eigen::VectorXd>), addOrUpdateTraining with force_of(cell) (the fused force).
  /// Returns the number of cells used.
  template <class Cells, class IsObstacle, class DescriptorOf, class ForceOf>
  std::size_t updateTraining(const Cells& cells, IsObstacle&& is_obstacle,
                             DescriptorOf&& descriptor_of, ForceOf&& force_of) {
    std::size_t used = 0;
    for (const CellIndex c : cells) {
      if (!is_obstacle(c)) continue;
      const std::optional<Eigen::VectorXd> d = descriptor_of(c);
      if (!d) continue;
      addOrUpdateTraining(c, *d, force_of(c));
      ++used;
    }
    return used;
  }

  // ---- apparent obstacles (p_geom = 0) whose prediction is kept ------------------------------
  /// Adds the cell or changes its descriptor. O(1) if its snapped descriptor is already
  /// queried, else O(n^2). @throw std::invalid_argument on a wrong dimension / non-finite value.
  void setObstacle(CellIndex cell, const Eigen::Ref<const Eigen::VectorXd>& descriptor);
  /// Forgets the cell (no-op if unknown).
  void removeObstacle(CellIndex cell);
  /// Batch form of setObstacle / removeObstacle.
  void updateObstacles(const std::vector<std::pair<CellIndex, Eigen::VectorXd>>& added_or_changed,
                       const std::vector<CellIndex>& removed);
  /// Replaces the whole obstacle set.
  void setObstacleCells(const std::vector<std::pair<CellIndex, Eigen::VectorXd>>& cells);

  // ---- results -------------------------------------------------------------------------------
  /// True once at least one training sample exists; before that every apparent obstacle is
  /// untraversable (Sec. 4.3).
  bool learned() const { return posterior_.gp().size() > 0; }
  /// Haptic ground truth for training cells, the shared prediction for obstacle cells, nullopt
  /// for any other cell.
  std::optional<ForcePrediction> prediction(CellIndex cell) const;
  /// What the GP predicts from the cell's appearance (the shared prediction of its snapped
  /// descriptor) for every obstacle cell, haptic ground truth or not; nullopt for any other
  /// cell. Tells whether a cell looks like what the robot has learned to be rigid, even where
  /// the bumper's own readings are in question.
  std::optional<ForcePrediction> appearancePrediction(CellIndex cell) const;
  /// The prediction at an arbitrary descriptor (snapped like the cells'), O(n^2).
  ForcePrediction predict(const Eigen::Ref<const Eigen::VectorXd>& descriptor) const;
  /// f(CellIndex, const ForcePrediction&) for every obstacle cell and every training cell
  /// (each once; unspecified order).
  template <class F>
  void forEachPrediction(F&& f) const {
    for (const auto& kv : obstacles_) {
      const auto t = training_.find(kv.first);
      f(kv.first, t != training_.end() ? hapticPrediction(t->second.force_N)
                                       : slotPrediction(kv.second->second.slot));
    }
    for (const auto& kv : training_) {
      if (obstacles_.count(kv.first) == 0) f(kv.first, hapticPrediction(kv.second.force_N));
    }
  }

  /// Changes F_trav and I_thr at run time (dynamic_reconfigure) without touching the training
  /// set or the posterior: p_predict of every kept prediction is recomputed from its mu_F
  /// (O(distinct descriptors)). @throw std::invalid_argument naming the field (the predictor is
  /// unchanged) if the values fail ForcePredictorParams::validate().
  void setThresholds(double traversable_force_N, double entropy_threshold_nat);

  /// One training cell.
  struct TrainingSample {
    CellIndex cell{};
    Eigen::VectorXd descriptor;  ///< snapped to descriptor_quantum, as the GP input
    double force_N = 0.0;        ///< the cell's force [N]; its GP sample's target is the mean
  };
  /// The training cells, grouped by GP sample in sample order, each sample's cells in the order
  /// they joined it. Feeding them back through addOrUpdateTraining in this order rebuilds the
  /// same GP (the snapped descriptors snap to themselves).
  std::vector<TrainingSample> trainingSet() const;

  /// Number of training cells.
  std::size_t trainingSize() const { return training_.size(); }
  /// Number of GP samples: the distinct snapped descriptors of the training cells.
  std::size_t trainingSampleCount() const { return sample_cells_.size(); }
  std::size_t obstacleCount() const { return obstacles_.size(); }
  /// Number of distinct snapped descriptors among the obstacle cells (= GP queries kept).
  std::size_t distinctDescriptorCount() const { return groups_.size(); }
  const ForcePredictorParams& params() const { return params_; }
  const GaussianProcess& gp() const { return posterior_.gp(); }
  /// Pre-allocates the posterior for this many distinct descriptors and training samples.
  void reserve(std::size_t descriptors, std::size_t samples) {
    posterior_.reserve(descriptors, samples);
  }

 private:
  struct Key {
    std::array<std::int32_t, 8> q{};
    bool operator==(const Key& o) const { return q == o.q; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept;
  };
  struct Group {
    std::size_t slot = 0;   // IncrementalPosterior query slot
    std::size_t cells = 0;  // obstacle cells sharing it
  };
  using GroupMap = std::unordered_map<Key, Group, KeyHash>;
  struct TrainingEntry {
    std::size_t sample = 0;  // GP sample index
    double force_N = 0.0;    // the cell's own force
  };

  // A snapped descriptor, stored inline (no allocation per cell: setObstacleCells snaps every
  // obstacle cell of every map update).
  using Snapped = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;
  Key quantise(const Eigen::Ref<const Eigen::VectorXd>& descriptor, Snapped& snapped,
               const char* who) const;
  void release(GroupMap::value_type* group);
  ForcePrediction hapticPrediction(double force_N) const;
  const ForcePrediction& slotPrediction(std::size_t slot) const { return slot_cache_[slot]; }
  ForcePrediction fromPosterior(const Prediction& p) const;
  void refreshSlot(std::size_t slot);
  void refreshAllSlots();

  ForcePredictorParams params_;
  IncrementalPosterior posterior_;
  GroupMap groups_;  // node-based: element pointers stay valid across rehashes
  std::unordered_map<CellIndex, GroupMap::value_type*, CellIndexHash> obstacles_;
  std::unordered_map<CellIndex, TrainingEntry, CellIndexHash> training_;
  std::unordered_map<Key, std::size_t, KeyHash> sample_of_key_;  // snapped descriptor -> sample
  std::vector<std::vector<CellIndex>> sample_cells_;  // per GP sample, in the order they joined
  // mu, sigma^2, entropy and p_predict per query slot, refreshed eagerly after every training
  // change (O(distinct descriptors) logs), so reading 100k cells is pure lookups.
  std::vector<ForcePrediction> slot_cache_;
  Eigen::VectorXd slot_mean_, slot_variance_;  // refreshAllSlots' scratch
  Eigen::ArrayXd slot_entropy_;
};

}  // namespace haptic_exploration
