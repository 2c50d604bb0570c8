#include "haptic_exploration/evaluation/mission_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace haptic_exploration::evaluation {

std::string MissionRecorderParams::validate() const {
  if (!(record_period_s > 0.0) || !std::isfinite(record_period_s))
    return "record_period_s must be > 0";
  if (max_series_samples == 1) return "max_series_samples must be 0 (no limit) or >= 2";
  if (!(section_explored_fraction > 0.0 && section_explored_fraction <= 1.0)) {
    return "section_explored_fraction must be in (0, 1]";
  }
  return {};
}

bool isUnresolvedObstacle(const Explorer& explorer, std::size_t i) {
  const TerrainModel& terrain = explorer.terrain();
  if (!terrain.params().learning_enabled) return false;
  const TerrainLayers& layers = terrain.layers();
  if (i >= layers.geometric.size() || layers.geometric.data()[i] != kGeomObstacle) return false;
  if (i < layers.depression.size() && layers.depression.data()[i] != 0) return false;
  if (i < layers.haptic_force.size() && std::isfinite(layers.haptic_force.data()[i])) return false;
  const float h = i < layers.predicted_entropy.size() ? layers.predicted_entropy.data()[i]
                                                      : std::numeric_limits<float>::quiet_NaN();
  // Learned: eq. (25)'s question, I_predict > I_thr (NaN: no prediction, no question).
  // Not yet learned: eq. (26) asks to touch every apparent obstacle.
  return !terrain.predictor().learned() || h > terrain.params().predictor.entropy_threshold_nat;
}

UnresolvedObstacles unresolvedObstacles(const Explorer& explorer) {
  UnresolvedObstacles out;
  out.mean_entropy_nat = std::numeric_limits<double>::quiet_NaN();
  const TerrainLayers& layers = explorer.terrain().layers();
  double sum = 0.0;
  std::size_t with_entropy = 0;
  for (std::size_t i = 0; i < layers.geometric.size(); ++i) {
    if (!isUnresolvedObstacle(explorer, i)) continue;
    ++out.cells;
    const float h = i < layers.predicted_entropy.size() ? layers.predicted_entropy.data()[i]
                                                        : std::numeric_limits<float>::quiet_NaN();
    if (std::isfinite(h)) {
      sum += h;
      ++with_entropy;
    }
  }
  if (with_entropy > 0) out.mean_entropy_nat = sum / static_cast<double>(with_entropy);
  return out;
}

std::string endReason(const Explorer& explorer) {
  switch (explorer.status().state) {
    case ExplorerState::kFinished:
      if (explorer.lastDecision().reason != DecisionReason::kFinished) {
        return "all_goals_tried";  // only blacklisted goals remained (explore_lite's stop)
      }
      // Algorithm 2 found no goal: it holds everywhere, or it ended on obstacles above I_thr
      // that were tried without effect or cannot be reached.
      return unresolvedObstacles(explorer).cells == 0 ? "finished" : "finished_unprobeable";
    case ExplorerState::kStopped:
      return "stopped";
    default:
      return {};
  }
}

MissionRecorder::MissionRecorder(world::WorldDescription world,
                                 const Eigen::Isometry3d& T_world_map, MissionRecorderParams params)
    : world_(std::move(world)), T_world_map_(T_world_map), params_(params) {
  if (const std::string m = params_.validate(); !m.empty()) {
    throw std::invalid_argument("MissionRecorderParams: " + m);
  }
  period_s_ = params_.record_period_s;
  if (params_.max_series_samples != 0) series_.reserve(params_.max_series_samples);
  for (const world::Section& s : world_.sections) {
    world::WorldDescription one = world_;
    one.sections = {s};
    section_reachable_m2_.push_back(one.reachableFloorArea_m2(0.02));
  }
}

MissionRecorder MissionRecorder::withoutGroundTruth(MissionRecorderParams params) {
  MissionRecorder recorder(world::WorldDescription{}, Eigen::Isometry3d::Identity(), params);
  recorder.ground_truth_ = false;
  return recorder;
}

Eigen::Isometry3d MissionRecorder::startPose(const world::WorldDescription& world) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(world.robot_start_yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
  T.translation() << world.robot_start_position_m.x(), world.robot_start_position_m.y(), 0.0;
  return T;
}

void MissionRecorder::reset() {
  series_.clear();
  next_record_s_ = 0.0;
  period_s_ = params_.record_period_s;
}

void MissionRecorder::exploredAreas(const Explorer& explorer, MissionResult& result) const {
  const ElevationMap& map = explorer.terrain().map();
  result.sections.clear();
  result.ground_truth = ground_truth_;
  if (!ground_truth_) {
    result.explored_area_m2 = explorer.terrain().observedAreaM2();
    result.reachable_area_m2 = 0.0;
    result.explored_fraction = 0.0;
    return;
  }
  const double cell_area = map.resolution() * map.resolution();
  std::vector<double> explored(world_.sections.size(), 0.0);
  map.forEachCell([&](CellIndex c, const ElevationCell&) {
    const int s = cellSection(map, c);
    if (s < 0) return;
    explored[static_cast<std::size_t>(s)] += cell_area;
  });
  result.explored_area_m2 = 0.0;
  result.reachable_area_m2 = 0.0;
  for (std::size_t i = 0; i < world_.sections.size(); ++i) {
    SectionResult r;
    r.name = world_.sections[i].name;
    r.reachable_area_m2 = section_reachable_m2_[i];
    // Cells straddling a section border or a wall can count a little more than the floor.
    r.explored_area_m2 = std::min(explored[i], r.reachable_area_m2);
    r.explored = r.reachable_area_m2 > 0.0 &&
                 r.explored_area_m2 >= params_.section_explored_fraction * r.reachable_area_m2;
    result.explored_area_m2 += r.explored_area_m2;
    result.reachable_area_m2 += r.reachable_area_m2;
    result.sections.push_back(r);
  }
  result.explored_fraction =
      result.reachable_area_m2 > 0.0 ? result.explored_area_m2 / result.reachable_area_m2 : 0.0;
}

int MissionRecorder::cellSection(const ElevationMap& map, CellIndex c) const {
  const Eigen::Vector2d cell0 = map.cellCenter(CellIndex{0, 0});
  if (map.resolution() != cache_resolution_m_ || cell0 != cache_cell0_m_) {
    section_cache_ = GridLayer<std::int16_t>();
    cache_resolution_m_ = map.resolution();
    cache_cell0_m_ = cell0;
  }
  if (!section_cache_.contains(c)) {
    // Grow the window to hold c, with room for the map to grow further.
    constexpr int kMargin = 64;
    CellIndex lo{c.x - kMargin, c.y - kMargin};
    CellIndex hi{c.x + kMargin, c.y + kMargin};
    if (!section_cache_.empty()) {
      const CellIndex o = section_cache_.origin();
      lo = {std::min(lo.x, o.x), std::min(lo.y, o.y)};
      hi = {std::max(hi.x, o.x + section_cache_.width() - 1),
            std::max(hi.y, o.y + section_cache_.height() - 1)};
    }
    GridLayer<std::int16_t> grown(lo, hi.x - lo.x + 1, hi.y - lo.y + 1, 0);
    for (std::size_t i = 0; i < section_cache_.size(); ++i) {
      grown[section_cache_.cellAt(i)] = section_cache_.data()[i];
    }
    section_cache_ = std::move(grown);
  }
  std::int16_t& cached = section_cache_[c];
  if (cached == 0) {
    const Eigen::Vector2d center = map.cellCenter(c);
    const Eigen::Vector2d p_world =
        (T_world_map_ * Eigen::Vector3d(center.x(), center.y(), 0.0)).head<2>();
    const int s = world_.sectionAt(p_world);
    const int section = s < 0 || world_.insideRigidFootprint(p_world) ? -1 : s;
    cached = static_cast<std::int16_t>(section + 2);
  }
  return cached - 2;
}

MissionSample MissionRecorder::sample(const Explorer& explorer, double sim_time_s) const {
  MissionSample s;
  const ExplorerStatus& status = explorer.status();
  s.sim_time_s = sim_time_s;
  s.observed_area_m2 =
      explorer.terrain().observedAreaM2();  // the map now, not at the last decision
  s.reason = toString(status.reason);
  s.reflex = status.looking_around ? "look_around" : toString(status.reflex);
  s.detail = status.detail;
  s.haptic_readings = status.haptic_readings;
  s.path_length_m = status.path_length_m;
  s.predictions = explorer.terrain().predictionSummary();
  s.entropy_histogram.assign(kEntropyBins, 0.0);
  for (float e : explorer.terrain().predictionEntropies()) {
    const double t = (e - kEntropyMin) / (kEntropyMax - kEntropyMin);
    const int bin = std::clamp(static_cast<int>(t * kEntropyBins), 0, kEntropyBins - 1);
    s.entropy_histogram[static_cast<std::size_t>(bin)] += 1.0;
  }
  MissionResult areas;
  exploredAreas(explorer, areas);
  s.explored_area_m2 = areas.explored_area_m2;
  s.section_explored_m2.reserve(areas.sections.size());
  for (const SectionResult& section : areas.sections) {
    s.section_explored_m2.push_back(section.explored_area_m2);
  }
  return s;
}

const MissionSample* MissionRecorder::record(const Explorer& explorer, double sim_time_s) {
  if (sim_time_s + 1e-9 < next_record_s_) return nullptr;
  if (params_.max_series_samples != 0 && series_.size() >= params_.max_series_samples) {
    // Full: every other sample goes, the grid becomes twice as coarse.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < series_.size(); i += 2) series_[kept++] = std::move(series_[i]);
    series_.resize(kept);
    period_s_ *= 2.0;
    next_record_s_ = series_.back().sim_time_s + period_s_;
    if (sim_time_s + 1e-9 < next_record_s_) return nullptr;  // off the coarser grid
  }
  next_record_s_ += period_s_;
  // A caller that skipped periods (a ROS node that started late or lags) records once and
  // resumes one period later, rather than once per missed period.
  if (next_record_s_ <= sim_time_s) next_record_s_ = sim_time_s + period_s_;
  series_.push_back(sample(explorer, sim_time_s));
  return &series_.back();
}

MissionResult MissionRecorder::finish(const Explorer& explorer, double sim_time_s,
                                      const std::string& reason, double wall_time_s) const {
  MissionResult result;
  result.series = series_;
  result.series.push_back(sample(explorer, sim_time_s));
  exploredAreas(explorer, result);
  const ExplorerStatus& status = explorer.status();
  result.finished_reason = reason;
  result.sim_time_s = sim_time_s;
  result.wall_time_s = wall_time_s;
  result.haptic_samples = status.haptic_readings;
  result.haptic_cells = status.haptic_cells;
  result.samplings = status.samplings;
  result.decisions = status.decisions;
  result.path_length_m = status.path_length_m;
  result.finished_detail = explorer.lastDecision().detail;
  const UnresolvedObstacles unresolved = unresolvedObstacles(explorer);
  result.unresolved_obstacle_cells = unresolved.cells;
  result.unresolved_mean_entropy_nat = unresolved.mean_entropy_nat;
  objectPredictions(explorer, result);
  return result;
}

void MissionRecorder::objectPredictions(const Explorer& explorer, MissionResult& result) const {
  const TerrainModel& terrain = explorer.terrain();
  const TerrainLayers& layers = terrain.layers();
  const double f_trav = terrain.params().predictor.traversable_force_N;
  const double grow = terrain.map().resolution();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.objects.clear();
  // Walls (thin rigid boxes, at least 3x as long as thick) are the arena, not terrain.
  const auto isWall = [](const world::WorldObject& o) {
    const double thin = std::min(o.size_m.x(), o.size_m.y());
    const double along = std::max(o.size_m.x(), o.size_m.y());
    return o.kind == world::ObjectKind::kRigid && o.shape == world::RigidShape::kBox &&
           thin <= 0.15 && along >= 3.0 * thin;
  };
  const auto worldPoint = [&](std::size_t i) {
    const Eigen::Vector2d center = terrain.map().cellCenter(layers.geometric.cellAt(i));
    return Eigen::Vector2d((T_world_map_ * Eigen::Vector3d(center.x(), center.y(), 0.0)).head<2>());
  };
  // The result row of each world object (-1: a wall).
  std::vector<int> row_of(world_.objects.size(), -1);
  for (std::size_t k = 0; k < world_.objects.size(); ++k) {
    const world::WorldObject& o = world_.objects[k];
    if (isWall(o)) continue;
    row_of[k] = static_cast<int>(result.objects.size());
    ObjectResult r;
    r.name = o.name;
    r.kind = o.kind == world::ObjectKind::kRigid   ? "rigid"
             : o.kind == world::ObjectKind::kCloth ? "cloth"
                                                   : "stalks";
    r.push_force_N = o.push_force_N;
    double force_sum = 0.0, entropy_sum = 0.0, haptic_sum = 0.0;
    std::size_t traversable = 0;
    for (std::size_t i = 0; i < layers.geometric.size(); ++i) {
      if (!o.footprintContains(worldPoint(i), grow)) continue;
      const float haptic = layers.haptic_force.data()[i];
      if (std::isfinite(haptic)) {
        ++r.haptic_cells;
        haptic_sum += haptic;
        continue;
      }
      const float force = layers.predicted_force.data()[i];
      if (!std::isfinite(force)) continue;
      ++r.predicted_cells;
      force_sum += force;
      entropy_sum += layers.predicted_entropy.data()[i];
      if (force <= f_trav) ++traversable;
    }
    const auto mean = [&](double sum, std::size_t n) { return n > 0 ? sum / n : nan; };
    r.mean_predicted_force_N = mean(force_sum, r.predicted_cells);
    r.mean_entropy_nat = mean(entropy_sum, r.predicted_cells);
    r.traversable_fraction =
        r.predicted_cells > 0 ? static_cast<double>(traversable) / r.predicted_cells : 0.0;
    r.mean_haptic_force_N = mean(haptic_sum, r.haptic_cells);
    result.objects.push_back(r);
  }
  // Where the unresolved cells lie: the first object (in world-file order) whose footprint holds
  // the cell, else elsewhere.
  result.unresolved_on_walls = 0;
  result.unresolved_elsewhere = 0;
  result.unresolved_outside_sections = 0;
  for (std::size_t i = 0; i < layers.geometric.size(); ++i) {
    if (!isUnresolvedObstacle(explorer, i)) continue;
    const Eigen::Vector2d p = worldPoint(i);
    std::size_t k = 0;
    while (k < world_.objects.size() && !world_.objects[k].footprintContains(p, grow)) ++k;
    if (k == world_.objects.size()) {
      ++result.unresolved_elsewhere;
      const bool in_a_section = std::any_of(world_.sections.begin(), world_.sections.end(),
                                            [&](const world::Section& s) { return s.contains(p); });
      if (!in_a_section) ++result.unresolved_outside_sections;
    } else if (row_of[k] < 0) {
      ++result.unresolved_on_walls;
    } else {
      ++result.objects[static_cast<std::size_t>(row_of[k])].unresolved_cells;
    }
  }
}

}  // namespace haptic_exploration::evaluation
