#include "common/mission_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "haptic_exploration/common/depth_projection.hpp"
#include "haptic_exploration/evaluation/mission_report.hpp"
#include "haptic_exploration/world/world_loader.hpp"

namespace haptic_exploration::tools {
namespace {

std::string prefixed(const std::string& prefix, const std::string& message) {
  return message.empty() ? std::string() : prefix + "." + message;
}

}  // namespace

MissionParams missionParams(const MissionConfig& config) {
  MissionParams p;
  p.simulator = config.simulator;
  p.camera = config.camera;
  p.explorer = config.explorer;
  p.calibration = config.calibration;
  return p;
}

std::string MissionParams::validate() const {
  if (world.empty()) return "world must name a world or a YAML file";
  if (!(max_sim_time_s > 0.0) || !std::isfinite(max_sim_time_s))
    return "max_sim_time_s must be > 0";
  if (!(control_period_s > 0.0) || !std::isfinite(control_period_s))
    return "control_period_s must be > 0";
  if (!(record_period_s > 0.0) || !std::isfinite(record_period_s))
    return "record_period_s must be > 0";
  if (!(section_explored_fraction > 0.0 && section_explored_fraction <= 1.0)) {
    return "section_explored_fraction must be in (0, 1]";
  }
  for (const std::string& m :
       {prefixed("simulator", simulator.validate()), prefixed("camera", camera.validate()),
        prefixed("explorer", explorer.validate()),
        prefixed("calibration", calibration.validate())}) {
    if (!m.empty()) return m;
  }
  return {};
}

MissionRunner::MissionRunner(MissionParams params)
    : params_(std::move(params)),
      world_(world::loadWorld(params_.world)),
      camera_([&] {
        if (const std::string m = params_.validate(); !m.empty()) {
          throw std::invalid_argument("MissionParams: " + m);
        }
        sim::RgbdCameraParams c = params_.camera;
        c.seed = params_.seed;
        c.project_cloud = false;  // the robot's side projects the filtered depth (run())
        return c;
      }()),
      depth_edges_(params_.explorer.terrain.map),
      calibration_(params_.calibration.build()) {
  params_.simulator.seed = params_.seed;
  params_.explorer.mode = params_.mode;
  params_.explorer.terrain.learning_enabled = params_.mode == ExplorationMode::kProposed;
  simulator_ = std::make_unique<sim::Simulator>(world_, params_.simulator);
  explorer_ = std::make_unique<Explorer>(params_.explorer);
  evaluation::MissionRecorderParams recorder;
  recorder.record_period_s = params_.record_period_s;
  recorder.section_explored_fraction = params_.section_explored_fraction;
  recorder_ =
      std::make_unique<evaluation::MissionRecorder>(world_, simulator_->T_world_odom(), recorder);
}

MissionRunner::~MissionRunner() = default;

evaluation::MissionResult MissionRunner::run(
    const std::function<void(const evaluation::MissionSample&)>& progress,
    double progress_period_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::size_t camera_frames = 0, bumper_readings = 0;
  std::string reason = "max_sim_time";
  std::vector<sim::ColoredMesh> meshes;
  RgbdFrame frame;
  ColoredPointCloud cloud;
  const double frame_period = 1.0 / params_.camera.rate_Hz;
  double next_frame_s = simulator_->time();
  double next_progress_s = simulator_->time() + progress_period_s;
  while (simulator_->time() < params_.max_sim_time_s) {
    simulator_->advance(params_.control_period_s);
    const double now = simulator_->time();
    for (const sim::BumperSample& b : simulator_->takeBumperSamples()) {
      // The servo reading is noisy around zero when the plate is free; the calibration is
      // defined for torques >= 0, so small negative readings are clamped to "no force".
      const double force = calibration_.force(std::max(0.0, b.torque_Nm));
      explorer_->addBumperForce(b.T_odom_bumper, force, b.stamp_s);
      ++bumper_readings;
    }
    // The pose comes from T_odom_base(); the queued odometry samples (what the ROS sim node
    // publishes) are not needed here.
    simulator_->takeOdometrySamples();
    const Eigen::Isometry3d T_odom_base = simulator_->T_odom_base();
    if (now + 1e-9 >= next_frame_s) {
      next_frame_s += frame_period;
      meshes.clear();
      simulator_->collectSceneMeshes(meshes);
      camera_.render(meshes, simulator_->cameraPose(), now, frame);
      // The robot's side, as camera_input's depth path: depth edges out, then the cloud, organised
      // (its size is the image's: no allocation per frame; the map skips the NaN points).
      depth_edges_.apply(frame.depth_m, frame.intrinsics);
      projectDepthImageOrganized(frame.intrinsics, frame.depth_m, frame.color, cloud);
      // The map frame is odom (the paper localises with the T265 alone).
      explorer_->addCloud(T_odom_base * simulator_->T_base_camera_optical(), cloud, now);
      ++camera_frames;
    }
    const VelocityCommand cmd = explorer_->update(T_odom_base, now);
    simulator_->setCommand({cmd.vx_mps, cmd.vy_mps, cmd.yaw_rate_rps});
    if (const evaluation::MissionSample* s = recorder_->record(*explorer_, now);
        s && progress && now + 1e-9 >= next_progress_s) {
      next_progress_s += progress_period_s;
      progress(*s);
    }
    if (const std::string end = evaluation::endReason(*explorer_); !end.empty()) {
      reason = end;
      break;
    }
  }
  evaluation::MissionResult result = recorder_->finish(
      *explorer_, simulator_->time(), reason,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  result.camera_frames = camera_frames;
  result.bumper_readings = bumper_readings;
  return result;
}

std::vector<std::string> writeMissionReport(const MissionRunner& runner,
                                            const evaluation::MissionResult& result,
                                            const std::string& out_dir) {
  evaluation::MissionReportContext context;
  context.world = runner.world().name;
  context.learning = runner.params().mode == ExplorationMode::kProposed;
  context.seed = runner.params().seed;
  context.driver = "mission_tool";
  context.robot_map = runner.simulator().T_odom_base().translation().head<2>();
  return evaluation::writeMissionReport(context, runner.explorer(), result, out_dir);
}

}  // namespace haptic_exploration::tools
