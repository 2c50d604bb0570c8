#include "haptic_exploration/learning/training_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "haptic_exploration/map/geometric_traversability.hpp"

namespace haptic_exploration {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

template <class A, class B>
bool sameWindow(const GridLayer<A>& a, const GridLayer<B>& b) {
  return a.origin() == b.origin() && a.width() == b.width() && a.height() == b.height();
}

std::string windowOf(CellIndex origin, int width, int height) {
  return "origin (" + std::to_string(origin.x) + ", " + std::to_string(origin.y) + "), " +
         std::to_string(width) + " x " + std::to_string(height);
}

template <class A, class B>
void requireSameWindow(const GridLayer<A>& reference, const GridLayer<B>& layer,
                       const std::string& who) {
  if (!sameWindow(reference, layer)) {
    throw std::invalid_argument(
        who + " covers " + windowOf(layer.origin(), layer.width(), layer.height()) +
        ", the elevation layer " +
        windowOf(reference.origin(), reference.width(), reference.height()));
  }
}

void requireConsistent(const TrainingMapView& map, const char* who) {
  if (sameWindow(map.elevation, map.color) && sameWindow(map.elevation, map.geometric) &&
      sameWindow(map.elevation, map.depression)) {
    return;
  }
  const std::string prefix = std::string(who) + ": map.";
  requireSameWindow(map.elevation, map.color, prefix + "color");
  requireSameWindow(map.elevation, map.geometric, prefix + "geometric");
  requireSameWindow(map.elevation, map.depression, prefix + "depression");
}

bool apparentObstacle(const TrainingMapView& map, CellIndex c) {
  return map.geometric.valueOr(c, kGeomUnknown) == kGeomObstacle &&
         map.depression.valueOr(c, 0) == 0;
}

}  // namespace

GridLayer<std::uint8_t> depressionLayer(const GridLayer<float>& elevation,
                                        const GridLayer<std::int8_t>& geometric,
                                        double max_step_height_m, int min_ground_cells) {
  requireSameWindow(elevation, geometric, "depressionLayer: geometric");
  if (min_ground_cells < 1) {
    throw std::invalid_argument("depressionLayer: min_ground_cells = " +
                                std::to_string(min_ground_cells) + " must be >= 1");
  }
  return depressionLayer(elevation, geometric, groundLayer(geometric, min_ground_cells),
                         max_step_height_m);
}

GridLayer<std::uint8_t> depressionLayer(const GridLayer<float>& elevation,
                                        const GridLayer<std::int8_t>& geometric,
                                        const GridLayer<std::uint8_t>& ground,
                                        double max_step_height_m) {
  requireSameWindow(elevation, geometric, "depressionLayer: geometric");
  requireSameWindow(elevation, ground, "depressionLayer: ground");
  if (!(max_step_height_m > 0.0) || !std::isfinite(max_step_height_m)) {
    throw std::invalid_argument("depressionLayer: max_step_height_m = " +
                                std::to_string(max_step_height_m) + " must be finite and > 0");
  }
  const double min_rise_m = 0.5 * max_step_height_m;
  GridLayer<std::uint8_t> out(geometric.origin(), geometric.width(), geometric.height(), 0);
  for (std::size_t i = 0; i < geometric.size(); ++i) {
    if (geometric.data()[i] != kGeomObstacle) continue;
    const CellIndex c = geometric.cellAt(i);
    float body = -std::numeric_limits<float>::infinity();
    float ground_m = std::numeric_limits<float>::infinity();
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const CellIndex q{c.x + dx, c.y + dy};
        const float z = elevation.valueOr(q, kNaN);
        if (!std::isfinite(z)) continue;
        if (std::abs(dx) <= 1 && std::abs(dy) <= 1) body = std::max(body, z);
        if (z < ground_m && ground.valueOr(q, 0) != 0) ground_m = z;
      }
    }
    // No ground nearby (inside a thick wall, say): no reference, so not a depression.
    if (std::isfinite(ground_m) && std::isfinite(body) && body - ground_m < min_rise_m) {
      out.data()[i] = 1;
    }
  }
  return out;
}

std::string TrainingSetParams::validate() const {
  if (const std::string m = histogram.validate(); !m.empty()) return "histogram." + m;
  if (!(max_training_force_N > 0.0) || !std::isfinite(max_training_force_N)) {
    return "max_training_force_N must be finite and > 0";
  }
  return {};
}

TrainingSet::TrainingSet(TrainingSetParams params)
    : params_([&] {
        if (const std::string m = params.validate(); !m.empty()) {
          throw std::invalid_argument("TrainingSetParams: " + m);
        }
        return params;
      }()),
      disc_(histogramDiscOffsets(params_.histogram)) {}

bool TrainingSet::isApparentObstacle(const TrainingMapView& map, CellIndex cell) const {
  requireConsistent(map, "TrainingSet::isApparentObstacle");
  return apparentObstacle(map, cell);
}

std::optional<Eigen::VectorXd> TrainingSet::descriptor(const TrainingMapView& map,
                                                       CellIndex cell) const {
  requireConsistent(map, "TrainingSet::descriptor");
  return descriptorOf(map, cell);
}

std::optional<Eigen::VectorXd> TrainingSet::descriptorOf(const TrainingMapView& map,
                                                         CellIndex cell) const {
  auto observed = [&](CellIndex q) { return std::isfinite(map.elevation.valueOr(q, kNaN)); };
  if (params_.descriptor == DescriptorKind::kHistogram) {
    const auto h = histogramDescriptor(cell, disc_, [&](CellIndex q) -> std::optional<Rgb8> {
      if (!observed(q)) return std::nullopt;
      return map.color[q];
    });
    if (!h) return std::nullopt;
    return Eigen::VectorXd(*h);
  }
  std::optional<CellIndex> tallest;
  float tallest_m = 0.0f;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const CellIndex q{cell.x + dx, cell.y + dy};
      if (!observed(q)) continue;
      const float z = map.elevation[q];
      if (!tallest || z > tallest_m) {
        tallest = q;
        tallest_m = z;
      }
    }
  }
  if (!tallest) return std::nullopt;
  return Eigen::VectorXd(abDescriptor(map.color[*tallest]));
}

double TrainingSet::target(double force_N) const {
  return std::min(force_N, params_.max_training_force_N);
}

std::size_t TrainingSet::train(const TrainingMapView& map,
                               const std::vector<HapticSample>& haptic_cells,
                               ForcePredictor& predictor) {
  requireConsistent(map, "TrainingSet::train");
  if (predictor.params().descriptor != params_.descriptor) {
    throw std::invalid_argument(
        "TrainingSet::train: predictor uses another descriptor kind than the training set");
  }
  std::vector<HapticSample> cells = haptic_cells;
  std::sort(cells.begin(), cells.end(),
            [](const HapticSample& a, const HapticSample& b) { return a.cell < b.cell; });
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const HapticSample& s = cells[i];
    const bool bad_force = !(s.force_N >= 0.0) || !std::isfinite(s.force_N);
    const bool twice = i > 0 && cells[i - 1].cell == s.cell;
    if (!bad_force && !twice) continue;
    const std::string where = "TrainingSet::train: haptic_cells cell (" + std::to_string(s.cell.x) +
                              ", " + std::to_string(s.cell.y) + ")";
    if (bad_force) {
      throw std::invalid_argument(where + " has force_N = " + std::to_string(s.force_N) +
                                  ", must be finite and >= 0");
    }
    throw std::invalid_argument(where + " appears twice");
  }
  // The whole burst goes in as one batch (one refresh of the predictions for all its cells).
  std::vector<ForcePredictor::TrainingUpdate> burst;
  for (const HapticSample& s : cells) {
    const double y = target(s.force_N);
    const auto learnt = learnt_.find(s.cell);
    if (learnt != learnt_.end() && learnt->second == y) continue;
    if (!apparentObstacle(map, s.cell)) continue;
    std::optional<Eigen::VectorXd> d = descriptorOf(map, s.cell);
    if (!d) continue;
    burst.push_back(ForcePredictor::TrainingUpdate{s.cell, std::move(*d), y});
  }
  if (burst.empty()) return 0;
  try {
    predictor.addOrUpdateTraining(burst);
    for (const ForcePredictor::TrainingUpdate& u : burst) learnt_[u.cell] = u.force_N;
  } catch (const std::runtime_error&) {
    // The batch's factorisation failed and left the predictor unchanged: one by one, so the
    // samples before the failing one are kept (here and in the predictor) and it throws.
    for (const ForcePredictor::TrainingUpdate& u : burst) {
      predictor.addOrUpdateTraining(u.cell, u.descriptor, u.force_N);
      learnt_[u.cell] = u.force_N;
    }
  }
  return burst.size();
}

std::vector<std::pair<CellIndex, Eigen::VectorXd>> TrainingSet::obstacleCells(
    const TrainingMapView& map) const {
  requireConsistent(map, "TrainingSet::obstacleCells");
  std::vector<std::pair<CellIndex, Eigen::VectorXd>> out;
  for (std::size_t i = 0; i < map.geometric.size(); ++i) {
    if (map.geometric.data()[i] != kGeomObstacle || map.depression.data()[i] != 0) continue;
    const CellIndex c = map.geometric.cellAt(i);
    if (auto d = descriptorOf(map, c)) out.emplace_back(c, std::move(*d));
  }
  return out;
}

std::size_t TrainingSet::update(const TrainingMapView& map,
                                const std::vector<HapticSample>& haptic_cells,
                                ForcePredictor& predictor) {
  const std::size_t used = train(map, haptic_cells, predictor);
  predictor.setObstacleCells(obstacleCells(map));
  return used;
}

void TrainingSet::restore(const ForcePredictor& predictor) {
  learnt_.clear();
  for (const ForcePredictor::TrainingSample& s : predictor.trainingSet()) {
    learnt_[s.cell] = s.force_N;
  }
}

}  // namespace haptic_exploration
