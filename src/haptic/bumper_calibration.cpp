#include "haptic_exploration/haptic/bumper_calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "haptic_exploration/haptic/bumper_calibration_params.hpp"

namespace haptic_exploration {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void checkPairs(const std::vector<double>& t, const std::vector<double>& f, const char* who) {
  if (t.size() != f.size()) {
    throw std::invalid_argument(std::string(who) + ": torques_Nm has " + std::to_string(t.size()) +
                                " values but forces_N has " + std::to_string(f.size()));
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(f[i])) {
      throw std::invalid_argument(std::string(who) + ": entry " + std::to_string(i) +
                                  " is not finite");
    }
    if (t[i] < 0.0) {
      throw std::invalid_argument(std::string(who) + ": torques_Nm[" + std::to_string(i) +
                                  "] = " + num(t[i]) + " is negative");
    }
  }
}

int sign(double v) { return (v > 0.0) - (v < 0.0); }

// One-sided three-point end slope with the shape-preserving limits of Fritsch-Butland (the
// same as scipy's PchipInterpolator).
double endSlope(double h0, double h1, double d0, double d1) {
  double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (sign(s) != sign(d0)) {
    s = 0.0;
  } else if (sign(d0) != sign(d1) && std::abs(s) > 3.0 * std::abs(d0)) {
    s = 3.0 * d0;
  }
  return s;
}

}  // namespace

const std::vector<double>& BumperCalibration::table4TorquesNm() {
  static const std::vector<double> t{0.0, 0.17, 0.34, 0.51, 0.60, 0.79, 10.0};
  return t;
}
const std::vector<double>& BumperCalibration::table4ForcesN() {
  static const std::vector<double> f{0.0, 1.05, 2.02, 3.10, 4.09, 6.34, 10e4};
  return f;
}

BumperCalibration BumperCalibration::table4() { return fromTable(); }

BumperCalibration BumperCalibration::fromTable(const std::vector<double>& torques_Nm,
                                               const std::vector<double>& forces_N) {
  checkPairs(torques_Nm, forces_N, "BumperCalibration::fromTable");
  const auto n = static_cast<Eigen::Index>(torques_Nm.size());
  if (n < 2) {
    throw std::invalid_argument("BumperCalibration::fromTable: need >= 2 knots, got " +
                                std::to_string(n));
  }
  for (Eigen::Index i = 1; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (!(torques_Nm[u] > torques_Nm[u - 1])) {
      throw std::invalid_argument(
          "BumperCalibration::fromTable: torques_Nm must be strictly "
          "increasing, but torques_Nm[" +
          std::to_string(i) + "] = " + num(torques_Nm[u]) + " <= " + num(torques_Nm[u - 1]));
    }
    if (forces_N[u] < forces_N[u - 1]) {
      throw std::invalid_argument(
          "BumperCalibration::fromTable: forces_N must not decrease, but "
          "forces_N[" +
          std::to_string(i) + "] = " + num(forces_N[u]) + " < " + num(forces_N[u - 1]));
    }
  }
  const Eigen::Map<const Eigen::ArrayXd> t(torques_Nm.data(), n);
  const Eigen::Map<const Eigen::ArrayXd> f(forces_N.data(), n);
  const Eigen::ArrayXd h = t.tail(n - 1) - t.head(n - 1);
  const Eigen::ArrayXd delta = (f.tail(n - 1) - f.head(n - 1)) / h;
  Eigen::ArrayXd d = Eigen::ArrayXd::Zero(n);
  if (n == 2) {
    d.setConstant(delta[0]);  // a straight line
  } else {
    // Interior: weighted harmonic mean of the neighbouring secants (0 at a flat step or an
    // extremum), which keeps each Hermite piece within its knots' range (Fritsch-Carlson).
    for (Eigen::Index k = 1; k < n - 1; ++k) {
      if (delta[k - 1] * delta[k] <= 0.0) continue;
      const double w1 = 2.0 * h[k] + h[k - 1];
      const double w2 = h[k] + 2.0 * h[k - 1];
      d[k] = (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k]);
    }
    d[0] = endSlope(h[0], h[1], delta[0], delta[1]);
    d[n - 1] = endSlope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
  }
  BumperCalibration c;
  c.kind_ = Kind::kSpline;
  c.t_ = torques_Nm;
  c.f_ = forces_N;
  c.slope_.assign(d.data(), d.data() + n);
  return c;
}

BumperCalibration BumperCalibration::fromPolynomialFit(const std::vector<double>& torques_Nm,
                                                       const std::vector<double>& forces_N) {
  checkPairs(torques_Nm, forces_N, "BumperCalibration::fromPolynomialFit");
  std::vector<double> distinct = torques_Nm;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() < 4) {
    throw std::invalid_argument(
        "BumperCalibration::fromPolynomialFit: a cubic needs >= 4 "
        "distinct torques, got " +
        std::to_string(distinct.size()));
  }
  const auto n = static_cast<Eigen::Index>(torques_Nm.size());
  Eigen::MatrixXd A(n, 4);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = torques_Nm[static_cast<std::size_t>(i)];
    A.row(i) << 1.0, t, t * t, t * t * t;
    b[i] = forces_N[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector4d c = A.colPivHouseholderQr().solve(b);
  BumperCalibration cal;
  cal.kind_ = Kind::kPolynomial;
  // Keep the data sorted by torque so min/max are the fitted range.
  std::vector<std::size_t> order(torques_Nm.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b2) { return torques_Nm[a] < torques_Nm[b2]; });
  for (const std::size_t i : order) {
    cal.t_.push_back(torques_Nm[i]);
    cal.f_.push_back(forces_N[i]);
  }
  cal.coeff_ = {c[0], c[1], c[2], c[3]};
  return cal;
}

double BumperCalibration::force(double torque_Nm) const {
  if (std::isnan(torque_Nm)) throw std::invalid_argument("BumperCalibration::force: torque is NaN");
  if (torque_Nm < 0.0) {
    throw std::invalid_argument("BumperCalibration::force: torque_Nm = " + num(torque_Nm) +
                                " is negative");
  }
  const double t = std::clamp(torque_Nm, t_.front(), t_.back());  // documented clamping
  if (kind_ == Kind::kPolynomial) {
    const double f = coeff_[0] + t * (coeff_[1] + t * (coeff_[2] + t * coeff_[3]));
    return std::max(0.0, f);
  }
  // Interval k with t_[k] <= t <= t_[k+1].
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  std::size_t k = static_cast<std::size_t>(it - t_.begin());
  k = k == 0 ? 0 : std::min(k - 1, t_.size() - 2);
  const double h = t_[k + 1] - t_[k];
  const double s = (t - t_[k]) / h;
  const double s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis on [t_k, t_k+1].
  return (2 * s3 - 3 * s2 + 1) * f_[k] + (s3 - 2 * s2 + s) * h * slope_[k] +
         (-2 * s3 + 3 * s2) * f_[k + 1] + (s3 - s2) * h * slope_[k + 1];
}

BumperCalibration BumperCalibration::fromYaml(const std::string& yaml_text_or_path) {
  YAML::Node root;
  std::string source = "YAML text";
  try {
    std::ifstream file(yaml_text_or_path);
    if (yaml_text_or_path.find('\n') == std::string::npos && file.good()) {
      source = "file '" + yaml_text_or_path + "'";
      root = YAML::LoadFile(yaml_text_or_path);
    } else {
      root = YAML::Load(yaml_text_or_path);
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("BumperCalibration::fromYaml: " + source + ": " + e.what());
  }
  const std::string who = "BumperCalibration::fromYaml (" + source + ")";
  if (!root.IsMap()) {
    throw std::invalid_argument(who + ": expected a map with key 'kind' (is '" +
                                yaml_text_or_path.substr(0, 80) + "' an existing file?)");
  }
  std::set<std::string> keys;
  for (const auto& kv : root) {
    if (!kv.first.IsScalar()) throw std::invalid_argument(who + ": a key must be a plain name");
    const std::string key = kv.first.Scalar();
    // yaml-cpp keeps one of two equal keys without a word: which table did the author mean?
    if (!keys.insert(key).second) {
      throw std::invalid_argument(who + ": duplicate key '" + key + "' (line " +
                                  std::to_string(kv.first.Mark().line + 1) + ")");
    }
    if (key != "kind" && key != "torques_Nm" && key != "forces_N") {
      throw std::invalid_argument(who + ": unknown key '" + key +
                                  "' (expected kind, torques_Nm, forces_N)");
    }
  }
  if (!root["kind"]) throw std::invalid_argument(who + ": missing key 'kind'");
  auto readList = [&](const char* key) {
    try {
      return root[key].as<std::vector<double>>();
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(who + ": key '" + key +
                                  "' must be a list of numbers: " + e.what());
    }
  };
  const std::string kind = root["kind"].as<std::string>();
  const bool has_t = static_cast<bool>(root["torques_Nm"]);
  const bool has_f = static_cast<bool>(root["forces_N"]);
  if (has_t != has_f) {
    throw std::invalid_argument(who + ": torques_Nm and forces_N must be given together");
  }
  if (kind == "spline") {
    return has_t ? fromTable(readList("torques_Nm"), readList("forces_N")) : table4();
  }
  if (kind == "polynomial") {
    if (!has_t) {
      throw std::invalid_argument(who + ": kind 'polynomial' needs torques_Nm and forces_N");
    }
    return fromPolynomialFit(readList("torques_Nm"), readList("forces_N"));
  }
  throw std::invalid_argument(who + ": key 'kind' must be 'spline' or 'polynomial', got '" + kind +
                              "'");
}

}  // namespace haptic_exploration

namespace haptic_exploration {

std::string BumperCalibrationParams::validate() const {
  if (kind != "spline" && kind != "polynomial") {
    return "calibration_kind must be spline or polynomial, got '" + kind + "'";
  }
  return {};
}

BumperCalibration BumperCalibrationParams::build() const {
  if (const std::string error = validate(); !error.empty()) throw std::invalid_argument(error);
  return kind == "spline" ? BumperCalibration::fromTable(torques_Nm, forces_N)
                          : BumperCalibration::fromPolynomialFit(torques_Nm, forces_N);
}

}  // namespace haptic_exploration
