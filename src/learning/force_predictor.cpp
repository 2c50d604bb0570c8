#include "haptic_exploration/learning/force_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

namespace haptic_exploration {
namespace {
constexpr double kTwoPiE = 2.0 * 3.14159265358979323846 * 2.71828182845904523536;
}  // namespace

ForcePredictorParams ForcePredictorParams::histogram() {
  ForcePredictorParams p;
  p.descriptor = DescriptorKind::kHistogram;
  p.gp.lengthscale = 0.4;  // Table 3, histogram features
  return p;
}

std::string ForcePredictorParams::validate() const {
  if (descriptor != DescriptorKind::kAb && descriptor != DescriptorKind::kHistogram) {
    return "ForcePredictorParams.descriptor is not a DescriptorKind";
  }
  const std::string gp_error = gp.validate();
  if (!gp_error.empty()) return "ForcePredictorParams.gp: " + gp_error;
  if (!std::isfinite(traversable_force_N) || traversable_force_N < 0.0) {
    return "ForcePredictorParams.traversable_force_N must be finite and >= 0, got " +
           std::to_string(traversable_force_N);
  }
  if (!std::isfinite(entropy_threshold_nat)) {
    return "ForcePredictorParams.entropy_threshold_nat must be finite";
  }
  if (!std::isfinite(descriptor_quantum) || descriptor_quantum <= 0.0) {
    return "ForcePredictorParams.descriptor_quantum must be finite and > 0, got " +
           std::to_string(descriptor_quantum);
  }
  return {};
}

namespace {
ForcePredictorParams checked(const ForcePredictorParams& p) {
  const std::string error = p.validate();
  if (!error.empty()) throw std::invalid_argument("ForcePredictor: " + error);
  return p;
}
}  // namespace

ForcePredictor::ForcePredictor(ForcePredictorParams params)
    : params_(checked(params)), posterior_(params.descriptorDim(), params.gp) {}

std::size_t ForcePredictor::KeyHash::operator()(const Key& k) const noexcept {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the 32-bit words
  for (const std::int32_t v : k.q) {
    h ^= static_cast<std::uint32_t>(v);
    h *= 1099511628211ull;
  }
  return static_cast<std::size_t>(h ^ (h >> 29));
}

ForcePredictor::Key ForcePredictor::quantise(const Eigen::Ref<const Eigen::VectorXd>& descriptor,
                                             Snapped& snapped, const char* who) const {
  const int d = params_.descriptorDim();
  if (descriptor.size() != d) {
    throw std::invalid_argument(std::string("ForcePredictor::") + who + ": descriptor has " +
                                std::to_string(descriptor.size()) + " entries, expected " +
                                std::to_string(d));
  }
  Key key;
  snapped.resize(d);
  for (int i = 0; i < d; ++i) {
    const double v = std::round(descriptor[i] / params_.descriptor_quantum);
    if (!std::isfinite(v) || std::abs(v) > 2e9) {
      throw std::invalid_argument(std::string("ForcePredictor::") + who + ": descriptor[" +
                                  std::to_string(i) + "] = " + std::to_string(descriptor[i]) +
                                  " is not finite or out of range");
    }
    key.q[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(v);
    snapped[i] = v * params_.descriptor_quantum;
  }
  return key;
}

bool ForcePredictor::addOrUpdateTraining(CellIndex cell,
                                         const Eigen::Ref<const Eigen::VectorXd>& descriptor,
                                         double force_N) {
  return addOrUpdateTraining(std::vector<TrainingUpdate>{{cell, descriptor, force_N}}) == 1;
}

std::size_t ForcePredictor::addOrUpdateTraining(const std::vector<TrainingUpdate>& updates) {
  // Validate and sort the burst first, so that nothing changes on a caller mistake. A cell's
  // first descriptor counts, its last force.
  const int d = params_.descriptorDim();
  std::unordered_map<CellIndex, double, CellIndexHash> force_of;  // every cell of the burst
  std::vector<std::pair<CellIndex, std::size_t>> joining;         // new cell, trained sample
  std::unordered_map<Key, std::size_t, KeyHash> fresh_of_key;     // key -> row of X
  std::vector<std::vector<CellIndex>> fresh_cells;                // per new sample
  std::vector<Key> fresh_keys;
  Eigen::MatrixXd X(static_cast<Eigen::Index>(updates.size()), d);
  Snapped snapped;
  std::size_t new_cells = 0;
  for (const TrainingUpdate& u : updates) {
    if (!std::isfinite(u.force_N)) {
      throw std::invalid_argument("ForcePredictor::addOrUpdateTraining: force_N is not finite");
    }
    const bool seen = training_.count(u.cell) != 0 || force_of.count(u.cell) != 0;
    force_of[u.cell] = u.force_N;
    if (seen) continue;
    ++new_cells;
    const Key key = quantise(u.descriptor, snapped, "addOrUpdateTraining");
    if (const auto trained = sample_of_key_.find(key); trained != sample_of_key_.end()) {
      joining.emplace_back(u.cell, trained->second);
      continue;
    }
    const auto [row, inserted] = fresh_of_key.emplace(key, fresh_cells.size());
    if (inserted) {
      X.row(static_cast<Eigen::Index>(fresh_cells.size())) = snapped.transpose();
      fresh_cells.emplace_back();
      fresh_keys.push_back(key);
    }
    fresh_cells[row->second].push_back(u.cell);
  }
  const auto forceOf = [&](CellIndex c) {
    const auto f = force_of.find(c);
    return f != force_of.end() ? f->second : training_.at(c).force_N;
  };
  // The mean force of a sample's cells and the ones joining it, in the order they joined.
  const auto meanForce = [&](const std::vector<CellIndex>& cells,
                             const std::vector<CellIndex>& joining_cells) {
    double sum = 0.0;
    for (const CellIndex c : cells) sum += forceOf(c);
    for (const CellIndex c : joining_cells) sum += forceOf(c);
    return sum / static_cast<double>(cells.size() + joining_cells.size());
  };
  const std::vector<CellIndex> none;

  // The trained samples the burst changes: the cells joining them, re-fused forces.
  std::map<std::size_t, std::vector<CellIndex>> joined;  // sample -> its new cells, in order
  for (const auto& [cell, sample] : joining) joined[sample].push_back(cell);
  std::map<std::size_t, bool> affected;  // sample -> its count changes
  for (const auto& [sample, cells] : joined) affected[sample] = true;
  for (const auto& [cell, force_N] : force_of) {
    const auto t = training_.find(cell);
    if (t != training_.end() && t->second.force_N != force_N)
      affected.emplace(t->second.sample, false);
  }
  std::vector<std::size_t> count_indices, counts, target_indices;
  std::vector<double> count_targets, targets;
  const auto gp_targets = posterior_.gp().targets();
  for (const auto& [sample, count_changes] : affected) {
    const auto j = joined.find(sample);
    const std::vector<CellIndex>& joining_cells = j != joined.end() ? j->second : none;
    const double target = meanForce(sample_cells_[sample], joining_cells);
    if (count_changes) {
      count_indices.push_back(sample);
      counts.push_back(sample_cells_[sample].size() + joining_cells.size());
      count_targets.push_back(target);
    } else if (target != gp_targets[static_cast<Eigen::Index>(sample)]) {
      target_indices.push_back(sample);
      targets.push_back(target);
    }
  }
  std::vector<double> fresh_y;
  std::vector<std::size_t> fresh_counts;
  for (const std::vector<CellIndex>& cells : fresh_cells) {
    fresh_y.push_back(meanForce(cells, none));
    fresh_counts.push_back(cells.size());
  }

  // Means of finite forces can still overflow (two forces of 1e308): refused here, before
  // anything changes, with the GP's own bound, so that the target step below cannot throw.
  for (const std::vector<double>* values : {&targets, &count_targets, &fresh_y}) {
    for (const double y : *values) {
      if (!(std::abs(y) <= GaussianProcess::kMaxAbsTarget)) {
        throw std::invalid_argument(
            "ForcePredictor::addOrUpdateTraining: the mean force of a descriptor's cells is " +
            std::to_string(y) + ", beyond +-1e150 (GaussianProcess::kMaxAbsTarget)");
      }
    }
  }
  const bool joins = !count_indices.empty(), fresh = !fresh_y.empty();
  if (joins || fresh || !target_indices.empty()) {
    // Each step leaves the posterior unchanged when it throws; when both steps that can throw
    // (a numerically failing factor) are in one burst, a copy is kept to return to, so the
    // predictor as a whole stays unchanged.
    std::optional<IncrementalPosterior> before;
    if (joins && fresh) before.emplace(posterior_);
    try {
      if (joins) posterior_.setReadings(count_indices, counts, count_targets);
      const auto k = static_cast<Eigen::Index>(fresh_y.size());
      if (k == 1) {  // the rank-one path
        posterior_.addSample(X.row(0).transpose(), fresh_y[0], fresh_counts[0]);
      } else if (k > 1) {
        posterior_.addSamples(X.topRows(k), Eigen::Map<const Eigen::VectorXd>(fresh_y.data(), k),
                              fresh_counts);
      }
    } catch (...) {
      if (before) posterior_ = std::move(*before);
      throw;
    }
    if (!target_indices.empty()) posterior_.setTargets(target_indices, targets);
  }

  // The bookkeeping, now that the GP holds the burst.
  for (const auto& [cell, force_N] : force_of) {
    if (const auto t = training_.find(cell); t != training_.end()) t->second.force_N = force_N;
  }
  for (const auto& [cell, sample] : joining) {
    training_.emplace(cell, TrainingEntry{sample, force_of.at(cell)});
    sample_cells_[sample].push_back(cell);
  }
  for (std::size_t r = 0; r < fresh_cells.size(); ++r) {
    const std::size_t sample = sample_cells_.size();
    sample_of_key_.emplace(fresh_keys[r], sample);
    for (const CellIndex c : fresh_cells[r]) {
      training_.emplace(c, TrainingEntry{sample, force_of.at(c)});
    }
    sample_cells_.push_back(std::move(fresh_cells[r]));
  }
  if (!joins && !fresh && target_indices.empty()) return new_cells;
  refreshAllSlots();
  return new_cells;
}

void ForcePredictor::release(GroupMap::value_type* group) {
  if (--group->second.cells == 0) {
    posterior_.removeQuery(group->second.slot);
    groups_.erase(group->first);
  }
}

void ForcePredictor::setObstacle(CellIndex cell,
                                 const Eigen::Ref<const Eigen::VectorXd>& descriptor) {
  Snapped snapped;
  const Key key = quantise(descriptor, snapped, "setObstacle");
  const auto existing = obstacles_.find(cell);
  if (existing != obstacles_.end() && existing->second->first == key) return;
  auto g = groups_.find(key);
  if (g == groups_.end()) {
    const std::size_t slot = posterior_.addQuery(snapped);
    refreshSlot(slot);
    g = groups_.emplace(key, Group{slot, 0}).first;
  }
  ++g->second.cells;
  GroupMap::value_type* group = &*g;
  if (existing != obstacles_.end()) {
    release(existing->second);
    existing->second = group;
  } else {
    obstacles_.emplace(cell, group);
  }
}

void ForcePredictor::removeObstacle(CellIndex cell) {
  const auto it = obstacles_.find(cell);
  if (it == obstacles_.end()) return;
  release(it->second);
  obstacles_.erase(it);
}

void ForcePredictor::updateObstacles(
    const std::vector<std::pair<CellIndex, Eigen::VectorXd>>& added_or_changed,
    const std::vector<CellIndex>& removed) {
  for (const CellIndex c : removed) removeObstacle(c);
  for (const auto& [c, d] : added_or_changed) setObstacle(c, d);
}

void ForcePredictor::setObstacleCells(
    const std::vector<std::pair<CellIndex, Eigen::VectorXd>>& cells) {
  std::vector<CellIndex> all;
  all.reserve(obstacles_.size());
  for (const auto& kv : obstacles_) all.push_back(kv.first);
  // Add first so shared descriptors keep their query (no re-solve), then drop the rest.
  std::vector<CellIndex> keep;
  keep.reserve(cells.size());
  for (const auto& [c, d] : cells) {
    setObstacle(c, d);
    keep.push_back(c);
  }
  std::sort(keep.begin(), keep.end());
  for (const CellIndex c : all) {
    if (!std::binary_search(keep.begin(), keep.end(), c)) removeObstacle(c);
  }
}

ForcePrediction ForcePredictor::hapticPrediction(double force_N) const {
  ForcePrediction p;
  p.mean_N = force_N;
  p.variance = 0.0;
  p.entropy_nat = -std::numeric_limits<double>::infinity();  // undefined (Sec. 4.3): no gain
  p.traversable = force_N <= params_.traversable_force_N;
  p.from_haptics = true;
  return p;
}

ForcePrediction ForcePredictor::fromPosterior(const Prediction& post) const {
  ForcePrediction p;
  p.mean_N = post.mean;
  p.variance = post.variance;
  p.entropy_nat = post.variance > 0.0 ? 0.5 * std::log(kTwoPiE * post.variance)
                                      : -std::numeric_limits<double>::infinity();
  // Not learned yet: every apparent obstacle is untraversable (Sec. 4.3).
  p.traversable = learned() && post.mean <= params_.traversable_force_N;
  p.from_haptics = false;
  return p;
}

void ForcePredictor::refreshSlot(std::size_t slot) {
  if (slot_cache_.size() < posterior_.slotCount()) slot_cache_.resize(posterior_.slotCount());
  slot_cache_[slot] = fromPosterior(posterior_.prediction(slot));
}

void ForcePredictor::refreshAllSlots() {
  // In slot order (a sequential sweep, not a walk over the hash map's nodes); the means,
  // variances and the logs of eq. (13) as whole vectors (Eigen's packet log).
  const std::size_t slots = posterior_.slotCount();
  slot_cache_.resize(slots);
  posterior_.predictions(slot_mean_, slot_variance_);
  const auto S = static_cast<Eigen::Index>(slots);
  slot_entropy_.resize(S);
  slot_entropy_ = 0.5 * (kTwoPiE * slot_variance_.array()).log();
  const bool learnt = learned();
  constexpr double kMinusInf = -std::numeric_limits<double>::infinity();
  for (std::size_t slot = 0; slot < slots; ++slot) {
    if (!posterior_.inUse(slot)) continue;
    const auto s = static_cast<Eigen::Index>(slot);
    ForcePrediction& p = slot_cache_[slot];
    p.mean_N = slot_mean_[s];
    p.variance = slot_variance_[s];
    p.entropy_nat = p.variance > 0.0 ? slot_entropy_[s] : kMinusInf;
    // Not learned yet: every apparent obstacle is untraversable (Sec. 4.3).
    p.traversable = learnt && p.mean_N <= params_.traversable_force_N;
    p.from_haptics = false;
  }
}

std::optional<ForcePrediction> ForcePredictor::prediction(CellIndex cell) const {
  const auto t = training_.find(cell);
  if (t != training_.end()) return hapticPrediction(t->second.force_N);
  const auto o = obstacles_.find(cell);
  if (o == obstacles_.end()) return std::nullopt;
  return slotPrediction(o->second->second.slot);
}

std::optional<ForcePrediction> ForcePredictor::appearancePrediction(CellIndex cell) const {
  const auto o = obstacles_.find(cell);
  if (o == obstacles_.end()) return std::nullopt;
  return slotPrediction(o->second->second.slot);
}

void ForcePredictor::setThresholds(double traversable_force_N, double entropy_threshold_nat) {
  ForcePredictorParams next = params_;
  next.traversable_force_N = traversable_force_N;
  next.entropy_threshold_nat = entropy_threshold_nat;
  if (const std::string error = next.validate(); !error.empty()) {
    throw std::invalid_argument("ForcePredictor::setThresholds: " + error);
  }
  params_ = next;
  refreshAllSlots();  // p_predict = mu_F <= F_trav (eq. 2) with the new F_trav
}

std::vector<ForcePredictor::TrainingSample> ForcePredictor::trainingSet() const {
  std::vector<TrainingSample> out;
  out.reserve(training_.size());
  const auto inputs = posterior_.gp().inputs();
  for (std::size_t sample = 0; sample < sample_cells_.size(); ++sample) {
    const Eigen::VectorXd descriptor = inputs.row(static_cast<Eigen::Index>(sample)).transpose();
    for (const CellIndex c : sample_cells_[sample]) {
      out.push_back(TrainingSample{c, descriptor, training_.at(c).force_N});
    }
  }
  return out;
}

ForcePrediction ForcePredictor::predict(const Eigen::Ref<const Eigen::VectorXd>& descriptor) const {
  Snapped snapped;
  quantise(descriptor, snapped, "predict");
  return fromPosterior(posterior_.gp().predict(snapped));
}

}  // namespace haptic_exploration
