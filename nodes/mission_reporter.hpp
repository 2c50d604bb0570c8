#pragma once
// The escape mission's report from inside the explorer nodelet (escape_mission.launch
// report_dir:=): the same MissionRecorder and report writer as haptic_exploration_mission, fed by
// the nodelet's Explorer on its control ticks, so a ROS-launched mission leaves the same
// report.json and PNG figures as the headless tool. The world file is the ground truth of the
// reachable floor, as in the tool; only the simulator has one (a replay's report has none).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "parameters.hpp"

namespace haptic_exploration {
class Explorer;
namespace evaluation {
class MissionRecorder;
}
}  // namespace haptic_exploration

namespace haptic_exploration::nodes {

/// The explorer's `~report/*` parameters (launch arguments, not in config/explorer.yaml).
struct MissionReportSettings {
  std::string dir;  ///< output folder; empty: no report, no end of mission
  /// The simulated world (worlds/<name>.yaml or a path), the ground truth of the sections;
  /// empty: none (replay.launch): the report gives the observed floor and the predictions.
  std::string world = "arena_indoor";
  std::uint32_t seed = 1;  ///< recorded in the report (the simulator's seed)
  /// > 0: the mission ends at this sim time ("max_sim_time"): report, then ROS shuts down.
  double max_sim_time_s = 0.0;
  double record_period_s = 1.0;     ///< time series resolution [s of sim time]
  double progress_period_s = 30.0;  ///< a progress line (ROS_INFO) this often; 0: none
  /// A section counts as explored when this fraction of its reachable floor was observed.
  double section_explored_fraction = 0.5;
  std::string validate() const;
};

template <class V>
void visitFields(V& v, MissionReportSettings& c) {
  v("dir", c.dir);
  v("world", c.world);
  v("seed", c.seed);
  v("max_sim_time_s", c.max_sim_time_s);
  v("record_period_s", c.record_period_s);
  v("progress_period_s", c.progress_period_s);
  v("section_explored_fraction", c.section_explored_fraction);
}

class MissionReporter {
 public:
  /// Reads `report/*` through the node's reader. Returns nullptr when report/dir is empty.
  /// @throw ParamError naming a bad parameter; std::runtime_error for a world that cannot load.
  /// `node`: the node's name, first in the reporter's log lines.
  static std::unique_ptr<MissionReporter> fromParams(ParamReader& reader, bool learning,
                                                     std::string node);

  MissionReporter(MissionReportSettings settings, bool learning, std::string node);
  ~MissionReporter();

  void countCloud() { ++camera_frames_; }
  void countForce() { ++bumper_readings_; }

  /// One control tick at `sim_time_s`: records the time series and ends the mission when the
  /// explorer finished or stopped, or max_sim_time_s is reached; then it writes the report.
  /// @return true once the report is written (the caller shuts ROS down).
  bool update(const Explorer& explorer, const std::optional<Eigen::Vector2d>& robot_map,
              double sim_time_s);

  /// Writes the report now if it is not written yet (the node shuts down before the mission
  /// ended): finished_reason "shutdown". Never throws (logs instead).
  void finishOnShutdown(const Explorer& explorer) noexcept;

  /// A mission that starts over (sim time jumped back): forgets the series and the counts.
  void reset();

  bool written() const { return written_; }
  const MissionReportSettings& settings() const { return settings_; }

 private:
  void write(const Explorer& explorer, const std::string& reason);

  std::string node_;
  MissionReportSettings settings_;
  bool learning_;
  std::unique_ptr<evaluation::MissionRecorder> recorder_;
  std::size_t camera_frames_ = 0;
  std::size_t bumper_readings_ = 0;
  double last_sim_time_s_ = 0.0;
  double next_progress_s_ = 0.0;
  double wall_start_s_ = -1.0;  ///< wall clock at the first tick (steady clock seconds)
  std::optional<Eigen::Vector2d> robot_map_;
  bool written_ = false;
};

}  // namespace haptic_exploration::nodes
