// Fuzzes the haptic path below the ROS node: what the haptic fuser does with each JointState
// effort (nodes/haptic_fuser_nodelet.cpp): Table 4's calibration of max(0, effort), then
// HapticMap::addReading at the bumper pose. The input is a sequence of readings (x, y, z, yaw
// as float, effort as float, stamp as double); refusals must be std::invalid_argument. The
// fused map must then save and load again with the same cells.

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "haptic_exploration/haptic/bumper_calibration.hpp"
#include "haptic_exploration/haptic/haptic_map.hpp"

using namespace haptic_exploration;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const BumperCalibration calibration = BumperCalibration::table4();
  fuzz::FuzzInput input(data, size);
  HapticMap haptic;
  for (int reading = 0; reading < 64 && input.remaining() > 0; ++reading) {
    // One take a statement: the evaluation order of function arguments is unspecified.
    double pose[4];
    for (double& v : pose) v = input.take<float>();
    Eigen::Isometry3d T_map_bumper = Eigen::Isometry3d::Identity();
    T_map_bumper.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
    T_map_bumper.linear() = Eigen::AngleAxisd(pose[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double effort = input.take<float>();
    const double stamp_s = input.take<double>();
    try {
      haptic.addReading(T_map_bumper, calibration.force(std::max(0.0, effort)), stamp_s);
    } catch (const std::invalid_argument&) {
    }
  }
  haptic.takeChangedCells();
  std::ostringstream out;
  haptic.save(out);
  std::istringstream in(out.str());
  const HapticMap reloaded = HapticMap::load(in);  // must not throw
  if (reloaded.size() != haptic.size()) {
    std::fprintf(stderr, "bumper_reading: %zu cells fused, %zu after save and load\n",
                 haptic.size(), reloaded.size());
    std::abort();
  }
  return 0;
}
