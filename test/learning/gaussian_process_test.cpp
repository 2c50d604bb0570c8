#include "haptic_exploration/learning/gaussian_process.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "haptic_exploration/learning/incremental_posterior.hpp"

namespace haptic_exploration {
namespace {

Eigen::MatrixXd randomMatrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols,
                             double lo = -1.0, double hi = 1.0) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = u(rng);
  return M;
}

// IncrementalPosterior keeps V in float (incremental_posterior.hpp): its refreshed posterior is
// held to these bounds against the all-double GaussianProcess::predict (sigma_exp = 1, targets
// within [0, 14] N). Queries computed from scratch (addQuery, setQueries) are exact to 1e-9.
constexpr double kFloatMeanBound = IncrementalPosterior::kMeanErrorBound_N;
constexpr double kFloatVarianceBound = IncrementalPosterior::kVarianceErrorBound_N2;

double kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const GaussianProcessParams& p) {
  return p.signal_stddev * p.signal_stddev *
         std::exp(-(a - b).norm() / (p.lengthscale * p.lengthscale));
}

// Reference: the textbook formulas with a dense inverse-free LDLT solve.
void densePosterior(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::MatrixXd& Xq,
                    const GaussianProcessParams& p, Eigen::VectorXd& mean, Eigen::VectorXd& var) {
  const Eigen::Index n = X.rows();
  Eigen::MatrixXd K(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) K(i, j) = kernel(X.row(i), X.row(j), p);
  K += p.noise_variance * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ks(n, Xq.rows());
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < Xq.rows(); ++j) Ks(i, j) = kernel(X.row(i), Xq.row(j), p);
  const double m = y.mean();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
  const Eigen::VectorXd alpha = lu.solve((y.array() - m).matrix());
  mean = (Ks.transpose() * alpha).array() + m;
  const Eigen::MatrixXd W = lu.solve(Ks);
  var = (p.signal_stddev * p.signal_stddev - (Ks.array() * W.array()).colwise().sum()).transpose();
}

class GaussianProcessRandom : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(GaussianProcessRandom, BatchPredictMatchesDirectDenseSolve) {
  const auto [dim, lengthscale] = GetParam();
  std::mt19937 rng(42);
  GaussianProcessParams params;
  params.lengthscale = lengthscale;
  const Eigen::MatrixXd X = randomMatrix(rng, 60, dim);
  const Eigen::VectorXd y = randomMatrix(rng, 60, 1, 0.0, 14.0);
  const Eigen::MatrixXd Xq = randomMatrix(rng, 700, dim, -1.5, 1.5);
  GaussianProcess gp(dim, params);
  gp.fit(X, y);
  Eigen::VectorXd mean, var, mean_ref, var_ref;
  gp.predict(Xq, mean, var);
  densePosterior(X, y, Xq, params, mean_ref, var_ref);
  EXPECT_LT((mean - mean_ref).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((var - var_ref).cwiseAbs().maxCoeff(), 1e-9);
  for (Eigen::Index j = 0; j < 20; ++j) {
    const Prediction p = gp.predict(Xq.row(j).transpose());
    EXPECT_NEAR(p.mean, mean_ref[j], 1e-9);
    EXPECT_NEAR(p.variance, var_ref[j], 1e-9);
  }
}

TEST_P(GaussianProcessRandom, IncrementalAddAndSetTargetEqualBatchFit) {
  const auto [dim, lengthscale] = GetParam();
  std::mt19937 rng(42);
  GaussianProcessParams params;
  params.lengthscale = lengthscale;
  const Eigen::MatrixXd X = randomMatrix(rng, 80, dim);
  Eigen::VectorXd y = randomMatrix(rng, 80, 1, 0.0, 14.0);
  GaussianProcess incremental(dim, params);
  for (Eigen::Index i = 0; i < X.rows(); ++i) incremental.add(X.row(i).transpose(), y[i]);
  y[3] = 7.5;
  y[79] = -2.0;
  incremental.setTarget(3, 7.5);
  incremental.setTarget(79, -2.0);
  GaussianProcess batch(dim, params);
  batch.fit(X, y);
  ASSERT_EQ(incremental.size(), 80u);
  EXPECT_NEAR(incremental.priorMean(), y.mean(), 1e-12);
  EXPECT_LT((incremental.choleskyLower().triangularView<Eigen::Lower>().toDenseMatrix() -
             batch.choleskyLower().triangularView<Eigen::Lower>().toDenseMatrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_LT((incremental.weights() - batch.weights()).cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::MatrixXd Xq = randomMatrix(rng, 300, dim, -1.5, 1.5);
  Eigen::VectorXd m1, v1, m2, v2;
  incremental.predict(Xq, m1, v1);
  batch.predict(Xq, m2, v2);
  EXPECT_LT((m1 - m2).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((v1 - v2).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_P(GaussianProcessRandom, PosteriorVarianceNeverExceedsPrior) {
  const auto [dim, lengthscale] = GetParam();
  std::mt19937 rng(42);
  GaussianProcessParams params;
  params.lengthscale = lengthscale;
  params.signal_stddev = 1.3;
  GaussianProcess gp(dim, params);
  gp.fit(randomMatrix(rng, 40, dim), randomMatrix(rng, 40, 1, 0.0, 14.0));
  Eigen::VectorXd mean, var;
  gp.predict(randomMatrix(rng, 2000, dim, -3.0, 3.0), mean, var);
  EXPECT_LE(var.maxCoeff(), 1.3 * 1.3 + 1e-12);
  EXPECT_GE(var.minCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(DimsAndLengthscales, GaussianProcessRandom,
                         ::testing::Combine(::testing::Values(2, 8), ::testing::Values(0.4, 1.0)));

TEST(GaussianProcess, FarFromDataPredictsTrainingMeanWithPriorEntropy) {
  GaussianProcess gp(2);
  gp.add(Eigen::Vector2d(0.0, 0.0), 1.1);
  gp.add(Eigen::Vector2d(0.1, 0.0), 2.5);
  gp.add(Eigen::Vector2d(0.0, 0.1), 13.9);
  const Prediction far = gp.predict(Eigen::Vector2d(60.0, -40.0));
  EXPECT_NEAR(far.mean, (1.1 + 2.5 + 13.9) / 3.0, 1e-9);
  EXPECT_NEAR(far.variance, 1.0, 1e-12);
  // 0.5 * log(2 pi e * 1) = 1.4189 nat: the entropy of the Table 5 columns never sampled.
  EXPECT_NEAR(far.entropy(), 1.418939, 1e-6);
}

TEST(GaussianProcess, EmptyModelReturnsPrior) {
  GaussianProcessParams params;
  params.signal_stddev = 2.0;
  const GaussianProcess gp(3, params);
  const Prediction p = gp.predict(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.mean, 0.0);
  EXPECT_EQ(p.variance, 4.0);
}

TEST(GaussianProcess, SingleSampleMatchesHandComputedPosterior) {
  GaussianProcess gp(1);
  gp.add(Eigen::VectorXd::Constant(1, 0.0), 3.0);
  // k = exp(-0.5), var = 1 - k^2 / 1.1, mean = prior mean 3 (y - m = 0).
  const Prediction p = gp.predict(Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_NEAR(p.mean, 3.0, 1e-12);
  EXPECT_NEAR(p.variance, 1.0 - std::exp(-1.0) / 1.1, 1e-12);
}

TEST(GaussianProcess, NearDuplicateInputsStayPositiveDefinite) {
  GaussianProcess gp(2);
  for (int i = 0; i < 500; ++i) gp.add(Eigen::Vector2d(0.3, 0.3 + 1e-13 * i), 2.0 + 0.01 * (i % 3));
  const Prediction p = gp.predict(Eigen::Vector2d(0.3, 0.3));
  EXPECT_NEAR(p.mean, 2.01, 1e-3);
  EXPECT_LT(p.variance, 1e-3);
}

TEST(GaussianProcess, FailedFactorisationThrowsRuntimeError) {
  // A noise variance far below the rounding of the kernel makes duplicates singular.
  GaussianProcessParams params;
  params.noise_variance = 1e-300;
  GaussianProcess gp(1, params);
  gp.add(Eigen::VectorXd::Constant(1, 0.0), 1.0);
  EXPECT_THROW(gp.add(Eigen::VectorXd::Constant(1, 0.0), 1.0), std::runtime_error);
  EXPECT_EQ(gp.size(), 1u);  // unchanged by the failure
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(3, 1);
  EXPECT_THROW(gp.fit(X, Eigen::VectorXd::Ones(3)), std::runtime_error);
  EXPECT_EQ(gp.size(), 1u);
}

TEST(GaussianProcess, NumericalFailuresNameTheParameterThatCausedThem) {
  // The failed factorisation names noise_variance against signal_stddev^2.
  GaussianProcessParams params;
  params.noise_variance = 1e-300;
  GaussianProcess gp(1, params);
  gp.add(Eigen::VectorXd::Constant(1, 0.0), 1.0);
  try {
    gp.add(Eigen::VectorXd::Constant(1, 0.0), 1.0);
    FAIL() << "a singular extension passed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("GaussianProcessParams.noise_variance = 1e-300 is too "
                                         "small against signal_stddev^2 = 1"),
              std::string::npos)
        << e.what();
  }
  try {
    gp.fit(Eigen::MatrixXd::Zero(3, 1), Eigen::VectorXd::Ones(3));
    FAIL() << "a singular fit passed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("noise_variance = 1e-300"), std::string::npos) << e.what();
  }
  // A length scale whose 1 / l^2 overflows would make the kernel's diagonal 0 * Inf = NaN: it is
  // refused up front, naming it (1e-170 is positive and finite).
  GaussianProcessParams tiny;
  tiny.lengthscale = 1e-170;
  EXPECT_EQ(tiny.validate(),
            "GaussianProcessParams.lengthscale = 1e-170 is too small: 1 / lengthscale^2 "
            "overflows");
  EXPECT_THROW(GaussianProcess(1, tiny), std::invalid_argument);
  GaussianProcessParams loud;
  loud.signal_stddev = 1e200;
  EXPECT_EQ(loud.validate(),
            "GaussianProcessParams.signal_stddev = 1e+200 is too large: signal_stddev^2 "
            "overflows");
  // The smallest length scales that do not overflow still factor: K is then the identity.
  GaussianProcessParams small;
  small.lengthscale = 1e-150;
  GaussianProcess sharp(1, small);
  sharp.add(Eigen::VectorXd::Constant(1, 0.0), 1.0);
  sharp.add(Eigen::VectorXd::Constant(1, 0.0), 3.0);
  sharp.add(Eigen::VectorXd::Constant(1, 1e-3), 2.0);
  EXPECT_EQ(sharp.size(), 3u);
}

TEST(GaussianProcess, BadArgumentsThrowInvalidArgumentNamingThem) {
  GaussianProcessParams bad;
  bad.lengthscale = 0.0;
  try {
    GaussianProcess gp(2, bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lengthscale"), std::string::npos);
  }
  EXPECT_THROW(GaussianProcess(0), std::invalid_argument);
  GaussianProcess gp(2);
  EXPECT_THROW(gp.add(Eigen::Vector3d(1, 2, 3), 1.0), std::invalid_argument);
  EXPECT_THROW(gp.add(Eigen::Vector2d(NAN, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(gp.add(Eigen::Vector2d(0, 0), NAN), std::invalid_argument);
  EXPECT_THROW(gp.setTarget(0, 1.0), std::invalid_argument);
  EXPECT_THROW(gp.predict(Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  Eigen::VectorXd m, v;
  EXPECT_THROW(gp.predict(Eigen::MatrixXd::Zero(4, 3), m, v), std::invalid_argument);
  EXPECT_THROW(gp.fit(Eigen::MatrixXd::Zero(4, 2), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

TEST(GaussianProcess, InfiniteInputsAndTargetsAreRefusedEverywhere) {
  const double inf = std::numeric_limits<double>::infinity();
  GaussianProcess gp(2);
  EXPECT_THROW(gp.add(Eigen::Vector2d(inf, 0), 1.0), std::invalid_argument);
  EXPECT_THROW(gp.add(Eigen::Vector2d(0, -inf), 1.0), std::invalid_argument);
  EXPECT_THROW(gp.add(Eigen::Vector2d(0, 0), inf), std::invalid_argument);
  EXPECT_THROW(gp.add(Eigen::Vector2d(0, 0), -inf), std::invalid_argument);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, 2);
  X(1, 0) = 1.0;
  Eigen::VectorXd y = Eigen::VectorXd::Ones(2);
  y[1] = inf;
  EXPECT_THROW(gp.fit(X, y), std::invalid_argument);
  y[1] = 1.0;
  X(0, 1) = -inf;
  EXPECT_THROW(gp.fit(X, y), std::invalid_argument);
  X(0, 1) = 0.0;
  gp.fit(X, y);
  EXPECT_THROW(gp.setTarget(0, inf), std::invalid_argument);
  EXPECT_THROW(gp.predict(Eigen::Vector2d(inf, 0)), std::invalid_argument);
  EXPECT_EQ(gp.size(), 2u);
}

TEST(GaussianProcess, FiniteTargetsThatOverflowToInfAreRefusedAndLeaveTheModel) {
  // 1.79e308 is finite, but L^-1 y (y / pivot, pivot 0.99 here) overflows, and so does the sum of
  // two 1e308 targets behind the prior mean: refused as bad arguments, not turned into NaN
  // predictions.
  GaussianProcess gp(1);
  gp.add(Eigen::VectorXd::Constant(1, 0.0), 1.0);
  const Prediction before = gp.predict(Eigen::VectorXd::Constant(1, 0.5));
  try {
    gp.add(Eigen::VectorXd::Constant(1, 1.0), 1.79e308);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("add: y = "), std::string::npos) << e.what();
  }
  EXPECT_EQ(gp.size(), 1u);
  EXPECT_THROW(gp.setTarget(0, 1.79e308), std::invalid_argument);
  const Prediction after = gp.predict(Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_EQ(after.mean, before.mean);
  EXPECT_EQ(after.variance, before.variance);
  Eigen::MatrixXd X(2, 1);
  X << 0.0, 1.0;
  EXPECT_THROW(gp.fit(X, Eigen::Vector2d(1e308, 1e308)), std::invalid_argument);
  EXPECT_EQ(gp.size(), 1u);
  EXPECT_EQ(gp.predict(Eigen::VectorXd::Constant(1, 0.5)).mean, before.mean);
  // At the bound, targets still fit and predict finitely (their squares stay finite).
  gp.fit(X, Eigen::Vector2d(1e150, -1e150));
  EXPECT_TRUE(std::isfinite(gp.predict(Eigen::VectorXd::Constant(1, 0.5)).mean));
}

// solveLower (an AVX2 forward substitution in 8-column blocks where the CPU has it) against
// Eigen's triangular solve: sizes around the block and 16-row steps, a factor grown by `add`
// (leading dimension = capacity > n) and one from `fit` (leading dimension = n).
TEST(GaussianProcess, SolveLowerEqualsEigensTriangularSolve) {
  std::mt19937 rng(42);
  for (const int n : {1, 5, 8, 9, 16, 17, 24, 25, 41, 137}) {
    const Eigen::MatrixXd X = randomMatrix(rng, n, 2, -3.0, 3.0);
    const Eigen::VectorXd y = randomMatrix(rng, n, 1, 0.0, 14.0);
    GaussianProcess grown(2), fitted(2);
    for (int i = 0; i < n; ++i) grown.add(X.row(i).transpose(), y[i]);
    fitted.fit(X, y);
    for (const GaussianProcess* gp : {&grown, &fitted}) {
      const Eigen::VectorXd b = randomMatrix(rng, n, 1);
      const Eigen::VectorXd want = gp->choleskyLower().triangularView<Eigen::Lower>().solve(b);
      Eigen::VectorXd got = b;
      gp->solveLower(got);
      EXPECT_LE((got - want).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + want.cwiseAbs().maxCoeff()))
          << "n " << n;
    }
  }
}

// kernelMatrix (AVX2 + libmvec's exp, four rows at a time, where available) against eq. (19)
// evaluated term by term (to a few ulp of exp's argument): row counts that are not multiples of 4,
// several columns, an input block inside a larger matrix (outer stride > rows), 1, 2 and 8
// dimensions.
TEST(GaussianProcess, KernelMatrixEqualsEquation19) {
  std::mt19937 rng(42);
  for (const int dim : {1, 2, 8}) {
    GaussianProcessParams params;
    params.signal_stddev = 1.7;
    params.lengthscale = dim == 8 ? 0.4 : 1.0;
    const GaussianProcess gp(dim, params);
    const Eigen::MatrixXd big = randomMatrix(rng, 1100, dim, -5.0, 5.0);
    const Eigen::MatrixXd B = randomMatrix(rng, 3, dim, -5.0, 5.0);
    for (const Eigen::Index rows : {1, 3, 4, 7, 1029}) {
      const auto A = big.middleRows(11, rows);
      Eigen::MatrixXd out(rows, B.rows());
      gp.kernelMatrix(A, B, out);
      for (Eigen::Index i = 0; i < rows; ++i) {
        for (Eigen::Index j = 0; j < B.rows(); ++j) {
          const double want = kernel(A.row(i).transpose(), B.row(j).transpose(), params);
          // exp amplifies the rounding of its argument: relative error ~ eps * |argument|.
          const double argument =
              (A.row(i) - B.row(j)).norm() / (params.lengthscale * params.lengthscale);
          ASSERT_NEAR(out(i, j), want, 1e-15 * (1.0 + argument) * want)
              << "dim " << dim << " row " << i;
        }
      }
    }
  }
}

TEST(IncrementalPosterior, RankOneRefreshEqualsFreshPredict) {
  std::mt19937 rng(42);
  for (const int dim : {2, 8}) {
    GaussianProcessParams params;
    params.lengthscale = dim == 2 ? 1.0 : 0.4;
    IncrementalPosterior post(dim, params);
    const Eigen::MatrixXd Xq = randomMatrix(rng, 400, dim, -1.5, 1.5);
    post.setQueries(Xq.topRows(200));  // queries before any data
    const Eigen::MatrixXd X = randomMatrix(rng, 60, dim);
    const Eigen::VectorXd y = randomMatrix(rng, 60, 1, 0.0, 14.0);
    for (Eigen::Index i = 0; i < 30; ++i) post.addSample(X.row(i).transpose(), y[i]);
    for (Eigen::Index j = 200; j < 400; ++j) post.addQuery(Xq.row(j).transpose());  // mid-way
    for (Eigen::Index i = 30; i < 60; ++i) post.addSample(X.row(i).transpose(), y[i]);
    post.setTarget(5, 9.0);
    post.setTarget(59, 0.5);
    post.removeQuery(17);
    Eigen::VectorXd mean, var;
    post.gp().predict(Xq, mean, var);
    double max_mean = 0.0, max_var = 0.0;
    for (std::size_t s = 0; s < post.slotCount(); ++s) {
      if (!post.inUse(s)) continue;
      max_mean = std::max(max_mean, std::abs(post.mean(s) - mean[static_cast<Eigen::Index>(s)]));
      max_var = std::max(max_var, std::abs(post.variance(s) - var[static_cast<Eigen::Index>(s)]));
    }
    EXPECT_LT(max_mean, kFloatMeanBound) << "dim " << dim;
    EXPECT_LT(max_var, kFloatVarianceBound) << "dim " << dim;
    EXPECT_EQ(post.queryCount(), 399u);
    // A re-used slot is computed afresh.
    const std::size_t slot = post.addQuery(Eigen::VectorXd::Zero(dim));
    EXPECT_EQ(slot, 17u);
    const Prediction fresh = post.gp().predict(Eigen::VectorXd::Zero(dim));
    EXPECT_NEAR(post.mean(slot), fresh.mean, 1e-9);
    EXPECT_NEAR(post.variance(slot), fresh.variance, 1e-9);
    // Undo of the last sample restores the previous posterior.
    const Prediction before = post.prediction(3);
    post.addSample(Eigen::VectorXd::Constant(dim, 0.2), 4.0);
    post.removeLastSample();
    EXPECT_NEAR(post.mean(3), before.mean, 1e-12);  // the kept double column: exact undo
    EXPECT_NEAR(post.variance(3), before.variance, 1e-12);
  }
}

// More queries than one refresh block (1024 rows) and samples across several 16-column panels,
// with the slot storage growing after samples exist (panels are reallocated and copied).
TEST(IncrementalPosterior, RefreshSpansRowBlocksPanelsAndGrowth) {
  std::mt19937 rng(42);
  IncrementalPosterior post(2);
  const Eigen::MatrixXd X = randomMatrix(rng, 41, 2);
  const Eigen::VectorXd y = randomMatrix(rng, 41, 1, 0.0, 14.0);
  const Eigen::MatrixXd Xq = randomMatrix(rng, 2500, 2, -1.5, 1.5);
  for (Eigen::Index j = 0; j < 70; ++j) post.addQuery(Xq.row(j).transpose());
  for (Eigen::Index i = 0; i < 21; ++i) post.addSample(X.row(i).transpose(), y[i]);
  for (Eigen::Index j = 70; j < Xq.rows(); ++j) post.addQuery(Xq.row(j).transpose());
  for (Eigen::Index i = 21; i < 41; ++i) post.addSample(X.row(i).transpose(), y[i]);
  post.setTarget(19, 3.0);  // a change that starts inside the second panel
  const IncrementalPosterior copy = post;
  post.addSample(Eigen::Vector2d(0.3, -0.2), 7.0);  // the copy must not see this
  Eigen::VectorXd mean, var;
  for (const IncrementalPosterior* p : {static_cast<const IncrementalPosterior*>(&post), &copy}) {
    p->gp().predict(Xq, mean, var);
    double max_mean = 0.0, max_var = 0.0;
    for (std::size_t s = 0; s < p->slotCount(); ++s) {
      const auto e = static_cast<Eigen::Index>(s);
      max_mean = std::max(max_mean, std::abs(p->mean(s) - mean[e]));
      max_var = std::max(max_var, std::abs(p->variance(s) - var[e]));
    }
    EXPECT_LT(max_mean, kFloatMeanBound) << "samples " << p->gp().size();
    EXPECT_LT(max_var, kFloatVarianceBound) << "samples " << p->gp().size();
  }
  EXPECT_EQ(copy.gp().size(), 41u);
  EXPECT_EQ(post.gp().size(), 42u);
}

// The float bound at the scale of the benchmark and of a long mission: 600 samples of A^AB-like
// data (l_exp = 1) and of A^hist-like data (l_exp = 0.4), every query refreshed 600 times.
TEST(IncrementalPosterior, FloatStorageStaysWithinTheStatedBoundAtSixHundredSamples) {
  std::mt19937 rng(7);
  for (const int dim : {2, 8}) {
    GaussianProcessParams params;
    params.lengthscale = dim == 2 ? 1.0 : 0.4;
    const double range = dim == 2 ? 5.0 : 0.5;
    IncrementalPosterior post(dim, params);
    const Eigen::MatrixXd Xq = randomMatrix(rng, 1500, dim, -range, range);
    post.setQueries(Xq);
    const Eigen::MatrixXd X = randomMatrix(rng, 600, dim, -range, range);
    const Eigen::VectorXd y = randomMatrix(rng, 600, 1, 0.0, 14.0);
    for (Eigen::Index i = 0; i < X.rows(); ++i) post.addSample(X.row(i).transpose(), y[i]);
    Eigen::VectorXd mean, var;
    post.gp().predict(Xq, mean, var);
    double max_mean = 0.0, max_var = 0.0;
    for (std::size_t s = 0; s < post.slotCount(); ++s) {
      const auto e = static_cast<Eigen::Index>(s);
      max_mean = std::max(max_mean, std::abs(post.mean(s) - mean[e]));
      max_var = std::max(max_var, std::abs(post.variance(s) - var[e]));
    }
    EXPECT_LT(max_mean, kFloatMeanBound) << "dim " << dim;
    EXPECT_LT(max_var, kFloatVarianceBound) << "dim " << dim;
  }
}

TEST(IncrementalPosterior, FailedSampleLeavesThePosteriorUnchanged) {
  GaussianProcessParams params;
  params.noise_variance = 1e-300;  // duplicates become numerically singular
  IncrementalPosterior post(1, params);
  post.addSample(Eigen::VectorXd::Constant(1, 0.0), 1.0);
  const std::size_t slot = post.addQuery(Eigen::VectorXd::Constant(1, 0.5));
  const Prediction before = post.prediction(slot);
  EXPECT_THROW(post.addSample(Eigen::VectorXd::Constant(1, 0.0), 2.0), std::runtime_error);
  EXPECT_THROW(post.addSample(Eigen::VectorXd::Constant(1, NAN), 2.0), std::invalid_argument);
  EXPECT_EQ(post.gp().size(), 1u);
  EXPECT_EQ(post.mean(slot), before.mean);
  EXPECT_EQ(post.variance(slot), before.variance);
  EXPECT_THROW(post.removeQuery(slot + 1), std::invalid_argument);
}

// A haptic burst as one batch: the same model as one add per sample (factor, L^-1 y, L^-1 1,
// predictions to 1e-12), for batch sizes across the AVX2 solve's 8-column strips, into an empty
// and a non-empty model; several targets in one setTargets equal one setTarget each.
TEST(GaussianProcess, AddBatchAndSetTargetsEqualOneCallPerSample) {
  std::mt19937 rng(42);
  for (const int dim : {2, 8}) {
    for (const int k : {1, 3, 7, 9, 20}) {
      for (const int n0 : {0, 37}) {
        const Eigen::MatrixXd X = randomMatrix(rng, n0 + k, dim);
        const Eigen::VectorXd y = randomMatrix(rng, n0 + k, 1, 0.0, 14.0);
        GaussianProcess one(dim), batch(dim);
        for (int i = 0; i < n0 + k; ++i) one.add(X.row(i).transpose(), y[i]);
        for (int i = 0; i < n0; ++i) batch.add(X.row(i).transpose(), y[i]);
        batch.addBatch(X.bottomRows(k), y.tail(k));
        ASSERT_EQ(batch.size(), one.size());
        const auto lower = [](const GaussianProcess& gp) {
          return Eigen::MatrixXd(gp.choleskyLower().triangularView<Eigen::Lower>());
        };
        EXPECT_LT((lower(batch) - lower(one)).cwiseAbs().maxCoeff(), 1e-12) << k << " " << n0;
        EXPECT_LT((batch.whitenedTargets() - one.whitenedTargets()).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((batch.whitenedOnes() - one.whitenedOnes()).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_NEAR(batch.priorMean(), one.priorMean(), 1e-12);
        const std::vector<std::size_t> indices = {0, static_cast<std::size_t>(n0 + k - 1), 0};
        const std::vector<double> targets = {3.0, 11.0, 5.0};  // index 0 twice: 5.0 wins
        batch.setTargets(indices, targets);
        for (std::size_t j = 0; j < indices.size(); ++j) one.setTarget(indices[j], targets[j]);
        const Eigen::MatrixXd Xq = randomMatrix(rng, 50, dim, -1.5, 1.5);
        Eigen::VectorXd m1, v1, m2, v2;
        one.predict(Xq, m1, v1);
        batch.predict(Xq, m2, v2);
        EXPECT_LT((m1 - m2).cwiseAbs().maxCoeff(), 1e-12) << k << " " << n0;
        EXPECT_LT((v1 - v2).cwiseAbs().maxCoeff(), 1e-12) << k << " " << n0;
      }
    }
  }
}

TEST(GaussianProcess, FailedAddBatchLeavesTheModelUnchanged) {
  GaussianProcessParams params;
  params.noise_variance = 1e-300;  // duplicates become numerically singular
  GaussianProcess gp(1, params);
  gp.add(Eigen::VectorXd::Constant(1, 0.0), 1.0);
  const Prediction before = gp.predict(Eigen::VectorXd::Constant(1, 0.5));
  Eigen::MatrixXd X(2, 1);
  X << 0.7, 0.0;
  EXPECT_THROW(gp.addBatch(X, Eigen::Vector2d(2.0, 3.0)), std::runtime_error);
  X(1, 0) = NAN;
  EXPECT_THROW(gp.addBatch(X, Eigen::Vector2d(2.0, 3.0)), std::invalid_argument);
  EXPECT_THROW(gp.addBatch(X, Eigen::Vector3d(2.0, 3.0, 4.0)), std::invalid_argument);
  EXPECT_THROW(gp.setTargets({0, 1}, {1.0, 2.0}), std::invalid_argument);  // index 1 of 1
  EXPECT_EQ(gp.size(), 1u);
  EXPECT_EQ(gp.targets()[0], 1.0);
  const Prediction after = gp.predict(Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_EQ(after.mean, before.mean);
  EXPECT_EQ(after.variance, before.variance);
}

// The rank-k refresh against the all-double predict, within the float bound: bursts of several
// sizes (a group of four weight vectors and a partial one), more queries than one block of
// 256 rows, samples across panels (n0 = 21 ends inside the second panel), then a batch of target
// changes; and one burst against the same samples added one by one.
TEST(IncrementalPosterior, RankKRefreshEqualsFreshPredictAndOneByOne) {
  std::mt19937 rng(42);
  for (const int dim : {2, 8}) {
    GaussianProcessParams params;
    params.lengthscale = dim == 2 ? 1.0 : 0.4;
    IncrementalPosterior burst(dim, params), one(dim, params);
    const Eigen::MatrixXd Xq = randomMatrix(rng, 700, dim, -1.5, 1.5);
    const Eigen::MatrixXd X = randomMatrix(rng, 60, dim);
    const Eigen::VectorXd y = randomMatrix(rng, 60, 1, 0.0, 14.0);
    for (IncrementalPosterior* p : {&burst, &one}) {
      p->setQueries(Xq);
      for (Eigen::Index i = 0; i < 21; ++i) p->addSample(X.row(i).transpose(), y[i]);
    }
    Eigen::Index at = 21;
    for (const Eigen::Index k : {7, 4, 1, 11, 16}) {
      burst.addSamples(X.middleRows(at, k), y.segment(at, k));
      for (Eigen::Index i = at; i < at + k; ++i) one.addSample(X.row(i).transpose(), y[i]);
      at += k;
    }
    ASSERT_EQ(at, 60);
    burst.setTargets({3, 40, 59}, {9.0, 0.5, 2.0});
    for (const auto& [i, t] : {std::pair<std::size_t, double>{3, 9.0}, {40, 0.5}, {59, 2.0}}) {
      one.setTarget(i, t);
    }
    Eigen::VectorXd mean, var;
    burst.gp().predict(Xq, mean, var);
    double max_mean = 0.0, max_var = 0.0, max_mean_one = 0.0, max_var_one = 0.0;
    for (std::size_t s = 0; s < burst.slotCount(); ++s) {
      const auto e = static_cast<Eigen::Index>(s);
      max_mean = std::max(max_mean, std::abs(burst.mean(s) - mean[e]));
      max_var = std::max(max_var, std::abs(burst.variance(s) - var[e]));
      max_mean_one = std::max(max_mean_one, std::abs(burst.mean(s) - one.mean(s)));
      max_var_one = std::max(max_var_one, std::abs(burst.variance(s) - one.variance(s)));
    }
    EXPECT_LT(max_mean, kFloatMeanBound) << "dim " << dim;
    EXPECT_LT(max_var, kFloatVarianceBound) << "dim " << dim;
    EXPECT_LT(max_mean_one, kFloatMeanBound) << "dim " << dim;
    EXPECT_LT(max_var_one, kFloatVarianceBound) << "dim " << dim;
    // Undo of the last sample of a burst restores the posterior of the burst's first k - 1.
    const Prediction before = burst.prediction(3);
    burst.addSamples(randomMatrix(rng, 3, dim), Eigen::Vector3d(1.0, 2.0, 3.0));
    for (int i = 0; i < 3; ++i) burst.removeLastSample();
    EXPECT_NEAR(burst.mean(3), before.mean, 1e-5);
    EXPECT_NEAR(burst.variance(3), before.variance, 1e-6);
  }
}

TEST(IncrementalPosterior, SetQueriesEqualsAddQuery) {
  std::mt19937 rng(42);
  IncrementalPosterior a(2), b(2);
  const Eigen::MatrixXd X = randomMatrix(rng, 20, 2);
  for (Eigen::Index i = 0; i < 20; ++i) {
    a.addSample(X.row(i).transpose(), static_cast<double>(i));
    b.addSample(X.row(i).transpose(), static_cast<double>(i));
  }
  const Eigen::MatrixXd Xq = randomMatrix(rng, 1100, 2);
  a.setQueries(Xq);
  for (Eigen::Index j = 0; j < Xq.rows(); ++j) b.addQuery(Xq.row(j).transpose());
  for (std::size_t s = 0; s < 1100; ++s) {
    ASSERT_NEAR(a.mean(s), b.mean(s), 1e-9);
    ASSERT_NEAR(a.variance(s), b.variance(s), 1e-9);
  }
}

}  // namespace
}  // namespace haptic_exploration
