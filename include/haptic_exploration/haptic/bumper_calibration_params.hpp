#pragma once
// The bumper calibration as the config files give it: the haptic_fuser node's calibration_kind,
// calibration_torques_Nm and calibration_forces_N (config/haptic_fuser.yaml). The mission tool
// reads the same keys (sim/mission_config.hpp), so both turn the servo torque into the same force.

#include <string>
#include <vector>

#include "haptic_exploration/haptic/bumper_calibration.hpp"

namespace haptic_exploration {

struct BumperCalibrationParams {
  /// "spline": the monotone cubic through the table (Table 4, the paper's indoor calibration);
  /// "polynomial": the least-squares cubic through the pairs (Fig. 13, its outdoor one).
  std::string kind = "spline";
  std::vector<double> torques_Nm = BumperCalibration::table4TorquesNm();
  std::vector<double> forces_N = BumperCalibration::table4ForcesN();

  /// Empty if the kind is known, else a message naming the field (the table's own checks are
  /// BumperCalibration's, see build()).
  std::string validate() const;
  /// The calibration: BumperCalibration::fromTable or fromPolynomialFit of the pairs.
  /// @throw std::invalid_argument for an unknown kind or with the table's problem.
  BumperCalibration build() const;

  bool operator==(const BumperCalibrationParams& other) const {
    return kind == other.kind && torques_Nm == other.torques_Nm && forces_N == other.forces_N;
  }
  bool operator!=(const BumperCalibrationParams& other) const { return !(*this == other); }
};

/// The config keys of BumperCalibrationParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, BumperCalibrationParams& p) {
  v("calibration_kind", p.kind);
  v("calibration_torques_Nm", p.torques_Nm);
  v("calibration_forces_N", p.forces_N);
}

}  // namespace haptic_exploration
