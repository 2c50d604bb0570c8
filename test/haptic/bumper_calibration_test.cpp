#include "haptic_exploration/haptic/bumper_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "haptic_exploration/haptic/bumper_calibration_params.hpp"

namespace haptic_exploration {
namespace {

TEST(BumperCalibration, Table4SplinePassesThroughEveryKnot) {
  const BumperCalibration cal = BumperCalibration::table4();
  const auto& t = BumperCalibration::table4TorquesNm();
  const auto& f = BumperCalibration::table4ForcesN();
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(f.back(), 1e5);  // the 10 N m limit row
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(cal.force(t[i]), f[i], 1e-9) << i;
}

TEST(BumperCalibration, Table4SlopesAreFritschCarlsonHarmonicMeans) {
  const BumperCalibration cal = BumperCalibration::table4();
  // Interior knot 0.17: secants 1.05/0.17 = 6.17647 and 0.97/0.17 = 5.70588, equal spacing, so
  // the weighted harmonic mean is 2 / (1/6.17647 + 1/5.70588) = 5.93186.
  EXPECT_NEAR(cal.slopes()[1], 2.0 / (0.17 / 1.05 + 0.17 / 0.97), 1e-9);
  // End knot 0: ((2 h0 + h1) d0 - h0 d1) / (h0 + h1) = (3 * 6.17647 - 5.70588) / 2 = 6.41176.
  EXPECT_NEAR(cal.slopes()[0], (3.0 * 1.05 / 0.17 - 0.97 / 0.17) / 2.0, 1e-9);
}

TEST(BumperCalibration, Table4BetweenKnotsMatchesHandComputedHermite) {
  const BumperCalibration cal = BumperCalibration::table4();
  // Midpoint of [0, 0.17]: (F0 + F1)/2 + h/8 (d0 - d1) = 0.525 + 0.02125 * (6.41176 - 5.93186).
  const double d0 = (3.0 * 1.05 / 0.17 - 0.97 / 0.17) / 2.0;
  const double d1 = 2.0 / (0.17 / 1.05 + 0.17 / 0.97);
  EXPECT_NEAR(cal.force(0.085), 0.525 + 0.17 / 8.0 * (d0 - d1), 1e-9);
  // Other values cross-checked with scipy.interpolate.PchipInterpolator on Table 4.
  EXPECT_NEAR(cal.force(0.25), 1.5054352468523424, 1e-9);
  EXPECT_NEAR(cal.force(0.555), 3.5604176546339596, 1e-9);
  EXPECT_NEAR(cal.force(0.7), 5.111410279954169, 1e-9);
  EXPECT_NEAR(cal.force(1.0), 63.00420891327864, 1e-7);
  EXPECT_NEAR(cal.force(5.0), 21163.786669009547, 1e-6);
}

TEST(BumperCalibration, Table4IsMonotoneBetweenKnotsIncludingTheLimitRow) {
  const BumperCalibration cal = BumperCalibration::table4();
  const auto& t = BumperCalibration::table4TorquesNm();
  const auto& f = BumperCalibration::table4ForcesN();
  double previous = cal.force(0.0);
  for (int i = 1; i <= 200000; ++i) {
    const double torque = 10.0 * i / 200000.0;
    const double force = cal.force(torque);
    ASSERT_GE(force, previous) << "at " << torque;
    previous = force;
  }
  // and each piece stays within its knots' forces
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    for (int j = 0; j <= 100; ++j) {
      const double force = cal.force(t[k] + (t[k + 1] - t[k]) * j / 100.0);
      ASSERT_GE(force, f[k] - 1e-9);
      ASSERT_LE(force, f[k + 1] + 1e-9);
    }
  }
}

TEST(BumperCalibration, OutsideTheTableIsClampedAndBadTorquesThrow) {
  const BumperCalibration cal = BumperCalibration::table4();
  EXPECT_EQ(cal.force(12.0), 1e5);
  const BumperCalibration shifted = BumperCalibration::fromTable({0.1, 0.2, 0.3}, {1.0, 2.0, 4.0});
  EXPECT_EQ(shifted.force(0.05), 1.0);
  EXPECT_EQ(shifted.force(0.5), 4.0);
  EXPECT_THROW(cal.force(-0.01), std::invalid_argument);
  EXPECT_THROW(cal.force(std::nan("")), std::invalid_argument);
}

TEST(BumperCalibration, BadTablesAreRejected) {
  EXPECT_THROW(BumperCalibration::fromTable({0.0, 0.2, 0.2}, {0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromTable({0.0, 0.3, 0.2}, {0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromTable({0.0, 0.1, 0.2}, {0, 2, 1}), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromTable({0.0, 0.1}, {0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromTable({0.0}, {0}), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromTable({-0.1, 0.1}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromTable({0.0, NAN}, {0, 1}), std::invalid_argument);
  try {
    BumperCalibration::fromTable({0.0, 0.3, 0.2}, {0, 1, 2});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("strictly increasing"), std::string::npos);
  }
}

TEST(BumperCalibration, PolynomialFitRecoversAnExactCubic) {
  // F = 0.5 + 2 t - 1 t^2 + 8 t^3 sampled without noise: least squares is exact.
  std::vector<double> t, f;
  for (int i = 0; i <= 10; ++i) {
    const double x = 0.08 * i;
    t.push_back(x);
    f.push_back(0.5 + 2 * x - x * x + 8 * x * x * x);
  }
  const BumperCalibration cal = BumperCalibration::fromPolynomialFit(t, f);
  EXPECT_EQ(cal.kind(), BumperCalibration::Kind::kPolynomial);
  ASSERT_EQ(cal.coefficients().size(), 4u);
  EXPECT_NEAR(cal.coefficients()[0], 0.5, 1e-9);
  EXPECT_NEAR(cal.coefficients()[1], 2.0, 1e-9);
  EXPECT_NEAR(cal.coefficients()[2], -1.0, 1e-9);
  EXPECT_NEAR(cal.coefficients()[3], 8.0, 1e-9);
  EXPECT_NEAR(cal.force(0.3), 0.5 + 0.6 - 0.09 + 8 * 0.027, 1e-9);
  EXPECT_NEAR(cal.force(2.0), cal.force(0.8), 1e-12);  // clamped to the fitted range
}

TEST(BumperCalibration, PolynomialFitIsLeastSquaresOnNoisyPairs) {
  // Five points, one off the cubic: the fit must minimise the squared residual, i.e. the
  // residual is orthogonal to the columns 1, t, t^2, t^3.
  const std::vector<double> t{0.0, 0.2, 0.4, 0.6, 0.8};
  const std::vector<double> f{0.0, 1.0, 2.5, 4.0, 7.0};
  const BumperCalibration cal = BumperCalibration::fromPolynomialFit(t, f);
  const auto& c = cal.coefficients();
  for (int p = 0; p < 4; ++p) {
    double dot = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double r = f[i] - (c[0] + c[1] * t[i] + c[2] * t[i] * t[i] + c[3] * std::pow(t[i], 3));
      dot += r * std::pow(t[i], p);
    }
    EXPECT_NEAR(dot, 0.0, 1e-9) << "power " << p;
  }
  EXPECT_THROW(BumperCalibration::fromPolynomialFit({0, 0.1, 0.1, 0.2}, {0, 1, 1, 2}),
               std::invalid_argument);
}

TEST(BumperCalibration, YamlSelectsKindAndRejectsUnknownKeys) {
  const BumperCalibration spline = BumperCalibration::fromYaml("kind: spline\n");
  EXPECT_EQ(spline.kind(), BumperCalibration::Kind::kSpline);
  EXPECT_NEAR(spline.force(0.51), 3.10, 1e-12);
  const BumperCalibration custom =
      BumperCalibration::fromYaml("kind: spline\ntorques_Nm: [0, 1]\nforces_N: [0, 2]\n");
  EXPECT_NEAR(custom.force(0.25), 0.5, 1e-12);
  const BumperCalibration poly = BumperCalibration::fromYaml(
      "kind: polynomial\ntorques_Nm: [0, 0.1, 0.2, 0.3, 0.4]\nforces_N: [0, 1, 2, 3, 4]\n");
  EXPECT_EQ(poly.kind(), BumperCalibration::Kind::kPolynomial);
  EXPECT_NEAR(poly.force(0.25), 2.5, 1e-9);
  EXPECT_THROW(BumperCalibration::fromYaml("kind: spline\ntorque_Nm: [0, 1]\n"),
               std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromYaml("kind: linear\n"), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromYaml("kind: polynomial\n"), std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromYaml("kind: spline\ntorques_Nm: [0, x]\nforces_N: [0, 1]\n"),
               std::invalid_argument);
  EXPECT_THROW(BumperCalibration::fromYaml("/no/such/calibration.yaml"), std::invalid_argument);
}

TEST(BumperCalibration, YamlRefusesADuplicateKeyNamingIt) {
  try {
    BumperCalibration::fromYaml(
        "kind: spline\ntorques_Nm: [0, 1]\nforces_N: [0, 2]\nforces_N: [0, 3]\n");
    FAIL() << "a duplicate key passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "BumperCalibration::fromYaml (YAML text): duplicate key 'forces_N' (line 4)");
  }
}

TEST(BumperCalibration, YamlLoadsFromAFilePath) {
  const std::string path = ::testing::TempDir() + "bumper_calibration_test.yaml";
  {
    std::ofstream out(path);
    out << "kind: spline\ntorques_Nm: [0, 0.5, 1]\nforces_N: [0, 1, 2]\n";
  }
  EXPECT_NEAR(BumperCalibration::fromYaml(path).force(0.75), 1.5, 1e-12);
}

TEST(BumperCalibrationParams, TheDefaultIsTable4AndAPolynomialIsTheCubicFit) {
  const BumperCalibrationParams table4;
  EXPECT_TRUE(table4.validate().empty());
  EXPECT_EQ(table4.build().kind(), BumperCalibration::Kind::kSpline);
  EXPECT_EQ(table4.build().force(0.34), 2.02);  // a knot of Table 4
  BumperCalibrationParams line;
  line.kind = "polynomial";
  line.torques_Nm = {0.0, 1.0, 2.0, 3.0};
  line.forces_N = {0.0, 6.0, 12.0, 18.0};
  EXPECT_EQ(line.build().kind(), BumperCalibration::Kind::kPolynomial);
  EXPECT_NEAR(line.build().force(2.5), 15.0, 1e-9);
  EXPECT_NE(line, table4);
}

TEST(BumperCalibrationParams, AnUnknownKindOrABadTableIsAnErrorNamingIt) {
  BumperCalibrationParams p;
  p.kind = "cubic";
  EXPECT_NE(p.validate().find("calibration_kind"), std::string::npos);
  EXPECT_THROW(p.build(), std::invalid_argument);
  p = {};
  p.forces_N.pop_back();  // one force fewer than torques
  EXPECT_TRUE(p.validate().empty());
  EXPECT_THROW(p.build(), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
