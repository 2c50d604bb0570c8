#pragma once
// Bumper calibration: servo torque [N m] -> force needed to push through [N] (paper Sec. 5.2,
// Table 4, and the outdoor calibration of Fig. 13).
//
// Two kinds:
//  - kSpline: a monotone piecewise-cubic Hermite interpolant (PCHIP, Fritsch-Carlson slopes with
//    the Fritsch-Butland harmonic mean, as scipy's PchipInterpolator) through a table. The paper
//    says "cubic spline"; a C2 interpolating spline (e.g. Eigen's unsupported SplineFitting)
//    through Table 4 overshoots badly because of its 10 N m -> 1e5 N limit row (the secant jumps
//    from ~12 N/(N m) to ~1e4 N/(N m)): it would report negative forces between 0 and 0.79 N m.
//    PCHIP is C1 and never leaves [F_k, F_k+1] between two knots, so it is monotone wherever the
//    table is. The slopes are computed with Eigen arrays in the .cpp.
//  - kPolynomial: a cubic F = c0 + c1 t + c2 t^2 + c3 t^3 fitted by least squares (Eigen's
//    column-pivoting Householder QR on the Vandermonde matrix) to (torque, force) pairs.
//
// Out-of-range torques are clamped, never extrapolated: below the first knot / fitted range the
// force is the value at the first torque, above the last it is the value at the last one (for
// Table 4 that is 1e5 N at >= 10 N m: "rigid"). Polynomial forces below 0 are clamped to 0 N.

#include <string>
#include <vector>

namespace haptic_exploration {

class BumperCalibration {
 public:
  enum class Kind { kSpline, kPolynomial };

  /// Table 4 of the paper (the 10 N m row is the paper's interpolation limit, not a measurement).
  static const std::vector<double>& table4TorquesNm();
  static const std::vector<double>& table4ForcesN();
  /// The default indoor calibration: fromTable(table4TorquesNm(), table4ForcesN()).
  static BumperCalibration table4();

  /// Monotone cubic (PCHIP) through the knots.
  /// @throw std::invalid_argument if the sizes differ, fewer than 2 knots, a value is not finite,
  ///        a torque is negative, torques are not strictly increasing or forces decrease.
  static BumperCalibration fromTable(const std::vector<double>& torques_Nm = table4TorquesNm(),
                                     const std::vector<double>& forces_N = table4ForcesN());

  /// Least-squares cubic through (torque, force) pairs, evaluated within [min, max] torque.
  /// @throw std::invalid_argument if the sizes differ, fewer than 4 distinct torques, a value is
  ///        not finite or a torque is negative.
  static BumperCalibration fromPolynomialFit(const std::vector<double>& torques_Nm,
                                             const std::vector<double>& forces_N);

  /// From YAML text or the path of a YAML file (a path is tried first when the string names an
  /// existing file). Keys:
  ///   kind: spline | polynomial      (required)
  ///   torques_Nm: [..]  forces_N: [..]  (spline: optional, default Table 4; polynomial: required)
  /// Unknown keys are an error (a misspelt key must not be silently ignored).
  /// @throw std::invalid_argument naming the key, the file or the YAML error.
  static BumperCalibration fromYaml(const std::string& yaml_text_or_path);

  /// Force [N] for a measured servo torque [N m]; clamped outside the table as documented above.
  /// @throw std::invalid_argument if torque_Nm is NaN or negative.
  double force(double torque_Nm) const;

  Kind kind() const { return kind_; }
  /// Torque range of the table / of the fitted data [N m].
  double minTorqueNm() const { return t_.front(); }
  double maxTorqueNm() const { return t_.back(); }
  /// Spline knots (kSpline) or the fitted data's torques/forces (kPolynomial).
  const std::vector<double>& torquesNm() const { return t_; }
  const std::vector<double>& forcesN() const { return f_; }
  /// kSpline: the Hermite slopes dF/dt at the knots [N / (N m)].
  const std::vector<double>& slopes() const { return slope_; }
  /// kPolynomial: c0..c3 (F in N, t in N m).
  const std::vector<double>& coefficients() const { return coeff_; }

 private:
  BumperCalibration() = default;
  Kind kind_ = Kind::kSpline;
  std::vector<double> t_, f_, slope_, coeff_;
};

}  // namespace haptic_exploration
