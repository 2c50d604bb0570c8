#include "haptic_exploration/haptic/kalman_force_fuser.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

namespace haptic_exploration {
namespace {

TEST(KalmanForceFuser, FirstMeasurementIsF0WithUnitPriorVariance) {
  const KalmanForceFuser fuser;
  FusedForce s;
  fuser.fuse(s, 3.0);
  EXPECT_EQ(s.measurements, 1u);
  EXPECT_DOUBLE_EQ(s.force_N, 3.0);
  EXPECT_DOUBLE_EQ(s.variance, 0.01 * 1.0 / (0.01 + 1.0));  // eq. (9) with sigma_0^2 = 1
}

TEST(KalmanForceFuser, TheMeasurementCountSaturatesInsteadOfWrappingToZero) {
  // k = 0 means "no measurement" (and a haptic file with it does not load).
  KalmanForceFuser fuser;
  FusedForce state{2.0, 0.01, std::numeric_limits<std::uint32_t>::max()};
  fuser.fuse(state, 2.0);
  EXPECT_EQ(state.measurements, std::numeric_limits<std::uint32_t>::max());
  EXPECT_DOUBLE_EQ(state.force_N, 2.0);
}

TEST(KalmanForceFuser, EqualMeasurementsShrinkVarianceAsEq9) {
  const KalmanForceFuser fuser;
  FusedForce s;
  for (int k = 1; k <= 50; ++k) {
    fuser.fuse(s, 2.0);
    EXPECT_DOUBLE_EQ(s.force_N, 2.0);
    EXPECT_NEAR(s.variance, 1.0 / (1.0 + k / 0.01), 1e-15) << k;  // 1/s_k^2 = 1/s_0^2 + k/s
  }
}

TEST(KalmanForceFuser, MatchesClosedFormAfterKMeasurements) {
  KalmanForceFuserParams params;
  params.sensor_variance = 0.04;
  params.initial_variance = 0.5;
  const KalmanForceFuser fuser(params);
  std::mt19937 rng(42);
  std::normal_distribution<double> z(2.5, 0.4);
  FusedForce s;
  double first = 0.0, sum = 0.0;
  for (int k = 1; k <= 40; ++k) {
    const double zk = z(rng);
    if (k == 1) first = zk;
    sum += zk;
    fuser.fuse(s, zk);
    const double precision = 1.0 / 0.5 + k / 0.04;
    EXPECT_NEAR(s.variance, 1.0 / precision, 1e-14);
    EXPECT_NEAR(s.force_N, (first / 0.5 + sum / 0.04) / precision, 1e-12);  // F_0 = z_1
  }
}

TEST(KalmanForceFuser, RejectsBadParamsAndMeasurements) {
  KalmanForceFuserParams bad;
  bad.sensor_variance = 0.0;
  EXPECT_THROW(KalmanForceFuser{bad}, std::invalid_argument);
  const KalmanForceFuser fuser;
  FusedForce s;
  EXPECT_THROW(fuser.fuse(s, std::nan("")), std::invalid_argument);
  EXPECT_EQ(s.measurements, 0u);
}

}  // namespace
}  // namespace haptic_exploration
