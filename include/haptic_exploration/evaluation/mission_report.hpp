#pragma once
// report.json and the PNG figures of a mission (Fig. 3-4, 7-9, 11-12, explored area vs time),
// written from the Explorer's final state and the recorded time series. The same writer serves
// haptic_exploration_mission and the explorer nodelet, so scripts/compare_missions.py reads both.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "haptic_exploration/evaluation/mission_recorder.hpp"

namespace haptic_exploration::evaluation {

/// What the report says about the run besides the result.
struct MissionReportContext {
  std::string world;     ///< world name
  bool learning = true;  ///< false = the paper's baseline ("mode": "baseline")
  std::uint32_t seed = 1;
  std::string driver = "mission_tool";  ///< who ran it: "mission_tool" or "ros"
  /// The robot's position in the map frame at the end, drawn on the traversability map.
  std::optional<Eigen::Vector2d> robot_map;
};

/// Writes report.json and the PNG figures into `out_dir` (created if missing); returns the
/// files written. @throw std::runtime_error naming a file that cannot be written.
std::vector<std::string> writeMissionReport(const MissionReportContext& context,
                                            const Explorer& explorer, const MissionResult& result,
                                            const std::string& out_dir);

}  // namespace haptic_exploration::evaluation
