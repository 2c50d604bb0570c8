#include "haptic_exploration/learning/force_predictor.hpp"

#include <cmath>
#include <limits>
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
                                             Eigen::VectorXd& snapped, const char* who) const {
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
  if (!std::isfinite(force_N)) {
    throw std::invalid_argument("ForcePredictor::addOrUpdateTraining: force_N is not finite");
  }
  const auto it = training_.find(cell);
  if (it != training_.end()) {
    if (it->second.force_N != force_N) {
      posterior_.setTarget(it->second.index, force_N);
      it->second.force_N = force_N;
      refreshAllSlots();
    }
    return false;
  }
  Eigen::VectorXd snapped;
  quantise(descriptor, snapped, "addOrUpdateTraining");
  posterior_.addSample(snapped, force_N);  // throws with the predictor unchanged
  training_.emplace(cell, TrainingEntry{posterior_.gp().size() - 1, force_N});
  refreshAllSlots();
  return true;
}

std::size_t ForcePredictor::addOrUpdateTraining(const std::vector<TrainingUpdate>& updates) {
  // Validate and sort the burst first, so that nothing changes on a caller mistake: new cells
  // (the first descriptor of a cell counts, its last force) and target changes of learnt ones.
  const int d = params_.descriptorDim();
  std::unordered_map<CellIndex, std::size_t, CellIndexHash> fresh;  // cell -> row of X / y
  std::vector<CellIndex> fresh_cells;
  Eigen::MatrixXd X(static_cast<Eigen::Index>(updates.size()), d);
  std::vector<double> y;
  std::unordered_map<CellIndex, double, CellIndexHash> changed;  // learnt cell -> new force
  Eigen::VectorXd snapped;
  for (const TrainingUpdate& u : updates) {
    if (!std::isfinite(u.force_N)) {
      throw std::invalid_argument("ForcePredictor::addOrUpdateTraining: force_N is not finite");
    }
    if (training_.count(u.cell) != 0) {
      changed[u.cell] = u.force_N;
      continue;
    }
    const auto f = fresh.find(u.cell);
    if (f != fresh.end()) {
      y[f->second] = u.force_N;
      continue;
    }
    quantise(u.descriptor, snapped, "addOrUpdateTraining");
    X.row(static_cast<Eigen::Index>(y.size())) = snapped.transpose();
    fresh.emplace(u.cell, y.size());
    fresh_cells.push_back(u.cell);
    y.push_back(u.force_N);
  }
  std::vector<std::size_t> indices;
  std::vector<double> targets;
  for (const auto& [cell, force_N] : changed) {
    const TrainingEntry& e = training_.at(cell);
    if (e.force_N == force_N) continue;
    indices.push_back(e.index);
    targets.push_back(force_N);
  }
  if (y.empty() && indices.empty()) return 0;
  if (!y.empty()) {
    const auto k = static_cast<Eigen::Index>(y.size());
    // Throws with the predictor unchanged. A single new cell takes the rank-one path.
    if (k == 1) {
      posterior_.addSample(X.row(0).transpose(), y[0]);
    } else {
      posterior_.addSamples(X.topRows(k), Eigen::Map<const Eigen::VectorXd>(y.data(), k));
    }
    const std::size_t first = posterior_.gp().size() - y.size();
    for (std::size_t j = 0; j < fresh_cells.size(); ++j) {
      training_.emplace(fresh_cells[j], TrainingEntry{first + j, y[j]});
    }
  }
  if (!indices.empty()) {
    posterior_.setTargets(indices, targets);
    for (const auto& [cell, force_N] : changed) training_.at(cell).force_N = force_N;
  }
  refreshAllSlots();
  return y.size();
}

void ForcePredictor::release(GroupMap::value_type* group) {
  if (--group->second.cells == 0) {
    posterior_.removeQuery(group->second.slot);
    groups_.erase(group->first);
  }
}

void ForcePredictor::setObstacle(CellIndex cell,
                                 const Eigen::Ref<const Eigen::VectorXd>& descriptor) {
  Eigen::VectorXd snapped;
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
  std::unordered_map<CellIndex, bool, CellIndexHash> keep;
  for (const auto& [c, d] : cells) {
    setObstacle(c, d);
    keep[c] = true;
  }
  for (const CellIndex c : all) {
    if (keep.count(c) == 0) removeObstacle(c);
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
  std::vector<TrainingSample> out(training_.size());
  const auto inputs = posterior_.gp().inputs();
  for (const auto& [cell, entry] : training_) {
    TrainingSample& s = out[entry.index];
    s.cell = cell;
    s.descriptor = inputs.row(static_cast<Eigen::Index>(entry.index)).transpose();
    s.force_N = entry.force_N;
  }
  return out;
}

ForcePrediction ForcePredictor::predict(const Eigen::Ref<const Eigen::VectorXd>& descriptor) const {
  Eigen::VectorXd snapped;
  quantise(descriptor, snapped, "predict");
  return fromPosterior(posterior_.gp().predict(snapped));
}

}  // namespace haptic_exploration
