#include "mission_reporter.hpp"

#include <ros/console.h>

#include <chrono>
#include <cmath>

#include "haptic_exploration/evaluation/mission_recorder.hpp"
#include "haptic_exploration/evaluation/mission_report.hpp"
#include "haptic_exploration/exploration/explorer.hpp"
#include "haptic_exploration/world/world_loader.hpp"
#include "node_log.hpp"

namespace haptic_exploration::nodes {
namespace {

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string MissionReportSettings::validate() const {
  if (!(max_sim_time_s >= 0.0) || !std::isfinite(max_sim_time_s))
    return "max_sim_time_s must be >= 0";
  if (!(progress_period_s >= 0.0)) return "progress_period_s must be >= 0";
  evaluation::MissionRecorderParams p;
  p.record_period_s = record_period_s;
  p.section_explored_fraction = section_explored_fraction;
  return p.validate();
}

std::unique_ptr<MissionReporter> MissionReporter::fromParams(ParamReader& reader, bool learning,
                                                             std::string node) {
  MissionReportSettings settings;
  {
    ParamReader::Scope scope(reader, "report");
    visitFields(reader, settings);
  }
  requireValid(settings, reader.fullName("report"));
  if (settings.dir.empty()) return nullptr;
  return std::make_unique<MissionReporter>(std::move(settings), learning, std::move(node));
}

MissionReporter::MissionReporter(MissionReportSettings settings, bool learning, std::string node)
    : node_(std::move(node)),
      settings_(std::move(settings)),
      learning_(learning),
      next_progress_s_(settings_.progress_period_s) {
  evaluation::MissionRecorderParams params;
  params.record_period_s = settings_.record_period_s;
  params.section_explored_fraction = settings_.section_explored_fraction;
  if (settings_.world.empty()) {
    recorder_ = std::make_unique<evaluation::MissionRecorder>(
        evaluation::MissionRecorder::withoutGroundTruth(params));
  } else {
    world::WorldDescription world = world::loadWorld(settings_.world);
    // The simulator's odom frame (= the explorer's map frame, hexapod_sim publishes map -> odom
    // as the identity) is the robot's start pose in the world.
    const Eigen::Isometry3d T_world_map = evaluation::MissionRecorder::startPose(world);
    recorder_ =
        std::make_unique<evaluation::MissionRecorder>(std::move(world), T_world_map, params);
  }
  NODE_INFO(node_, "the mission report goes to %s/ (%s%s)", settings_.dir.c_str(),
            recorder_->hasGroundTruth() ? ("world " + recorder_->world().name).c_str()
                                        : "no ground truth: observed floor and predictions",
            settings_.max_sim_time_s > 0.0
                ? (", ends at " + std::to_string(settings_.max_sim_time_s) + " s sim time").c_str()
                : "");
}

MissionReporter::~MissionReporter() = default;

bool MissionReporter::update(const Explorer& explorer,
                             const std::optional<Eigen::Vector2d>& robot_map, double sim_time_s) {
  if (written_) return true;
  if (wall_start_s_ < 0.0) wall_start_s_ = steadySeconds();
  last_sim_time_s_ = sim_time_s;
  if (robot_map) robot_map_ = robot_map;
  const evaluation::MissionSample* s = recorder_->record(explorer, sim_time_s);
  if (s && settings_.progress_period_s > 0.0 && sim_time_s + 1e-9 >= next_progress_s_) {
    // The mission tool's progress line.
    next_progress_s_ = sim_time_s + settings_.progress_period_s;
    NODE_INFO(node_,
              "mission: t=%6.0f s  explored %5.1f m^2  mode %-13s reflex %-12s haptic %5zu  "
              "obstacles %5zu (sure %5zu, passable %5zu)",
              s->sim_time_s, s->explored_area_m2, s->reason.c_str(), s->reflex.c_str(),
              s->haptic_readings, s->predictions.obstacle_cells, s->predictions.sure,
              s->predictions.traversable);
  }
  std::string reason = evaluation::endReason(explorer);
  if (reason.empty() && settings_.max_sim_time_s > 0.0 && sim_time_s >= settings_.max_sim_time_s) {
    reason = "max_sim_time";
  }
  if (reason.empty()) return false;
  write(explorer, reason);
  return true;
}

void MissionReporter::finishOnShutdown(const Explorer& explorer) noexcept {
  if (written_) return;
  try {
    write(explorer, "shutdown");
  } catch (const std::exception& e) {
    NODE_ERROR(node_, "mission report not written: %s", e.what());
  }
}

void MissionReporter::reset() {
  recorder_->reset();
  camera_frames_ = bumper_readings_ = 0;
  last_sim_time_s_ = 0.0;
  next_progress_s_ = settings_.progress_period_s;
  wall_start_s_ = -1.0;
  robot_map_.reset();
}

void MissionReporter::write(const Explorer& explorer, const std::string& reason) {
  written_ = true;  // once, whatever happens below
  const double wall = wall_start_s_ < 0.0 ? 0.0 : steadySeconds() - wall_start_s_;
  evaluation::MissionResult result = recorder_->finish(explorer, last_sim_time_s_, reason, wall);
  result.camera_frames = camera_frames_;
  result.bumper_readings = bumper_readings_;
  evaluation::MissionReportContext context;
  context.world = recorder_->world().name;
  context.learning = learning_;
  context.seed = settings_.seed;
  context.driver = "ros";
  context.robot_map = robot_map_;
  const auto files = evaluation::writeMissionReport(context, explorer, result, settings_.dir);
  NODE_INFO(node_,
            "mission over (%s) at %.1f s sim time, %.1f s wall: explored %.1f of %.1f m^2 "
            "(%.0f %%), %zu haptic samples; wrote %zu files to %s/",
            reason.c_str(), result.sim_time_s, result.wall_time_s, result.explored_area_m2,
            result.reachable_area_m2, 100.0 * result.explored_fraction, result.haptic_samples,
            files.size(), settings_.dir.c_str());
}

}  // namespace haptic_exploration::nodes
