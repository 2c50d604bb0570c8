#include "common/mission_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "haptic_exploration/sim/world_loader.hpp"

namespace haptic_exploration::tools {
namespace {

std::string prefixed(const std::string& prefix, const std::string& message) {
  return message.empty() ? std::string() : prefix + "." + message;
}

}  // namespace

std::string MissionParams::validate() const {
  if (world.empty()) return "world must name a world or a YAML file";
  if (!(max_sim_time_s > 0.0) || !std::isfinite(max_sim_time_s)) return "max_sim_time_s must be > 0";
  if (!(control_period_s > 0.0) || !std::isfinite(control_period_s)) return "control_period_s must be > 0";
  if (!(record_period_s > 0.0) || !std::isfinite(record_period_s)) return "record_period_s must be > 0";
  if (!(section_explored_fraction > 0.0 && section_explored_fraction <= 1.0)) {
    return "section_explored_fraction must be in (0, 1]";
  }
  for (const std::string& m : {prefixed("simulator", simulator.validate()),
                               prefixed("camera", camera.validate()),
                               prefixed("explorer", explorer.validate())}) {
    if (!m.empty()) return m;
  }
  return {};
}

MissionRunner::MissionRunner(MissionParams params)
    : params_(std::move(params)),
      world_(sim::loadWorld(params_.world)),
      camera_([&] {
        if (const std::string m = params_.validate(); !m.empty()) {
          throw std::invalid_argument("MissionParams: " + m);
        }
        sim::RgbdCameraParams c = params_.camera;
        c.seed = params_.seed;
        return c;
      }()),
      calibration_(BumperCalibration::table4()) {
  params_.simulator.seed = params_.seed;
  params_.explorer.terrain.learning_enabled = params_.learning;
  // The information gain asks what the camera sees from a cell: its real mounting height.
  params_.explorer.terrain.information_gain.camera_height_m = params_.simulator.camera_height_m;
  simulator_ = std::make_unique<sim::Simulator>(world_, params_.simulator);
  explorer_ = std::make_unique<Explorer>(params_.explorer);
  for (const sim::Section& s : world_.sections) {
    sim::WorldDescription one = world_;
    one.sections = {s};
    section_reachable_m2_.push_back(one.reachableFloorArea_m2(0.02));
  }
}

MissionRunner::~MissionRunner() = default;

void MissionRunner::exploredAreas(MissionResult& result) const {
  const ElevationMap& map = explorer_->terrain().map();
  const Eigen::Isometry3d T_world_map = simulator_->T_world_odom();
  const double cell_area = map.resolution() * map.resolution();
  std::vector<double> explored(world_.sections.size(), 0.0);
  map.forEachCell([&](CellIndex c, const ElevationCell&) {
    const Eigen::Vector2d center = map.cellCenter(c);
    const Eigen::Vector2d p_world = (T_world_map * Eigen::Vector3d(center.x(), center.y(), 0.0)).head<2>();
    const int s = world_.sectionAt(p_world);
    if (s < 0 || world_.insideRigidFootprint(p_world)) return;
    explored[static_cast<std::size_t>(s)] += cell_area;
  });
  result.sections.clear();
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

MissionSample MissionRunner::sample() const {
  MissionSample s;
  const ExplorerStatus& status = explorer_->status();
  s.sim_time_s = simulator_->time();
  s.observed_area_m2 = status.observed_area_m2;
  s.reason = toString(status.reason);
  s.reflex = status.looking_around ? "look_around" : toString(status.reflex);
  s.detail = status.detail;
  s.haptic_readings = status.haptic_readings;
  s.predictions = explorer_->terrain().predictionSummary();
  s.entropy_histogram.assign(kEntropyBins, 0.0);
  for (float e : explorer_->terrain().predictionEntropies()) {
    const double t = (e - kEntropyMin) / (kEntropyMax - kEntropyMin);
    const int bin = std::clamp(static_cast<int>(t * kEntropyBins), 0, kEntropyBins - 1);
    s.entropy_histogram[static_cast<std::size_t>(bin)] += 1.0;
  }
  return s;
}

MissionResult MissionRunner::run(const std::function<void(const MissionSample&)>& progress,
                                 double progress_period_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  MissionResult result;
  std::vector<sim::ColoredMesh> meshes;
  sim::RgbdFrame frame;
  const double frame_period = 1.0 / params_.camera.rate_hz;
  double next_frame_s = simulator_->time();
  double next_record_s = simulator_->time();
  double next_progress_s = simulator_->time() + progress_period_s;
  result.finished_reason = "max_sim_time";
  while (simulator_->time() < params_.max_sim_time_s) {
    simulator_->advance(params_.control_period_s);
    const double now = simulator_->time();
    for (const sim::BumperSample& b : simulator_->takeBumperSamples()) {
      // The servo reading is noisy around zero when the plate is free; the calibration is
      // defined for torques >= 0, so small negative readings are clamped to "no force".
      const double force = calibration_.force(std::max(0.0, b.torque_Nm));
      explorer_->addBumperForce(b.T_odom_bumper, force, b.stamp_s);
      ++result.bumper_readings;
    }
    const Eigen::Isometry3d T_odom_base = simulator_->T_odom_base();
    if (now + 1e-9 >= next_frame_s) {
      next_frame_s += frame_period;
      meshes.clear();
      simulator_->collectSceneMeshes(meshes);
      camera_.render(meshes, simulator_->cameraPose(), now, frame);
      // The map frame is odom (the paper localises with the T265 alone).
      explorer_->addCloud(T_odom_base * simulator_->T_base_camera_optical(), frame.cloud_optical, now);
      ++result.camera_frames;
    }
    const VelocityCommand cmd = explorer_->update(T_odom_base, now);
    simulator_->setCommand({cmd.vx_mps, cmd.vy_mps, cmd.yaw_rate_rps});
    if (now + 1e-9 >= next_record_s) {
      next_record_s += params_.record_period_s;
      MissionSample s = sample();
      MissionResult areas;
      exploredAreas(areas);
      s.explored_area_m2 = areas.explored_area_m2;
      result.series.push_back(s);
      if (progress && now + 1e-9 >= next_progress_s) {
        next_progress_s += progress_period_s;
        progress(s);
      }
    }
    const ExplorerState state = explorer_->status().state;
    if (state == ExplorerState::kFinished) {
      // "finished": Algorithm 2 found nothing to explore and no obstacle above I_thr;
      // "all_goals_tried": only blacklisted goals remained (explore_lite's stop).
      result.finished_reason = explorer_->lastDecision().reason == DecisionReason::kFinished
                                   ? "finished"
                                   : "all_goals_tried";
      break;
    }
    if (state == ExplorerState::kStopped) {
      result.finished_reason = "stopped";
      break;
    }
  }
  MissionSample last = sample();
  exploredAreas(result);
  last.explored_area_m2 = result.explored_area_m2;
  result.series.push_back(last);
  const ExplorerStatus& status = explorer_->status();
  result.sim_time_s = simulator_->time();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.haptic_samples = status.haptic_readings;
  result.haptic_cells = status.haptic_cells;
  result.samplings = status.samplings;
  result.decisions = status.decisions;
  return result;
}

}  // namespace haptic_exploration::tools
