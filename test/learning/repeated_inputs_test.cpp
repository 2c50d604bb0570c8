// Samples that stand for several readings at one input (GaussianProcess::add with readings,
// setReadings; IncrementalPosterior::setReadings; ForcePredictor's one sample per trained
// descriptor) against the same readings given as separate samples.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptic_exploration/learning/force_predictor.hpp"
#include "haptic_exploration/learning/gaussian_process.hpp"
#include "haptic_exploration/learning/incremental_posterior.hpp"

namespace haptic_exploration {
namespace {

// The float bounds of incremental_posterior.hpp (sigma_exp = 1, targets within [0, 14] N).
constexpr double kFloatMeanBound = IncrementalPosterior::kMeanErrorBound_N;
constexpr double kFloatVarianceBound = IncrementalPosterior::kVarianceErrorBound_N2;

struct Readings {
  Eigen::MatrixXd inputs;                   // one row per distinct input
  std::vector<std::vector<double>> values;  // the readings at each input
};

Readings randomReadings(std::mt19937& rng, int distinct, int dim, int max_repeats) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), force(0.0, 14.0);
  std::uniform_int_distribution<int> repeats(1, max_repeats);
  Readings r;
  r.inputs.resize(distinct, dim);
  for (Eigen::Index i = 0; i < r.inputs.size(); ++i) r.inputs.data()[i] = u(rng);
  for (int i = 0; i < distinct; ++i) {
    r.values.emplace_back();
    for (int k = repeats(rng); k > 0; --k) r.values.back().push_back(force(rng));
  }
  return r;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return s / static_cast<double>(v.size());
}

// Every reading as its own sample: the reference.
GaussianProcess separateSamples(const Readings& r, const GaussianProcessParams& params) {
  std::vector<Eigen::Index> rows;
  std::vector<double> y;
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    for (const double v : r.values[i]) {
      rows.push_back(static_cast<Eigen::Index>(i));
      y.push_back(v);
    }
  }
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), r.inputs.cols());
  for (std::size_t j = 0; j < rows.size(); ++j) {
    X.row(static_cast<Eigen::Index>(j)) = r.inputs.row(rows[j]);
  }
  GaussianProcess gp(static_cast<int>(r.inputs.cols()), params);
  gp.fit(X, Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())));
  return gp;
}

void expectSamePosterior(const GaussianProcess& got, const GaussianProcess& want,
                         const Eigen::MatrixXd& queries, double tolerance) {
  Eigen::VectorXd gm, gv, wm, wv;
  got.predict(queries, gm, gv);
  want.predict(queries, wm, wv);
  EXPECT_NEAR(got.priorMean(), want.priorMean(), tolerance);
  EXPECT_LT((gm - wm).cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LT((gv - wv).cwiseAbs().maxCoeff(), tolerance);
}

// Every kept query against a fresh double predict, within the float bounds.
void expectWithinTheFloatBound(const IncrementalPosterior& post) {
  double worst_mean = 0.0, worst_var = 0.0;
  for (std::size_t slot = 0; slot < post.slotCount(); ++slot) {
    const Prediction want = post.gp().predict(post.queryInput(slot));
    worst_mean = std::max(worst_mean, std::abs(post.mean(slot) - want.mean));
    worst_var = std::max(worst_var, std::abs(post.variance(slot) - want.variance));
  }
  EXPECT_LT(worst_mean, kFloatMeanBound);
  EXPECT_LT(worst_var, kFloatVarianceBound);
}

TEST(RepeatedInputs, OneSampleOfRReadingsIsTheirSeparateSamplesPosterior) {
  std::mt19937 rng(3);
  GaussianProcessParams params;
  params.lengthscale = 0.7;
  const Readings r = randomReadings(rng, 25, 3, 6);
  const GaussianProcess want = separateSamples(r, params);
  const Eigen::MatrixXd queries = Eigen::MatrixXd::Random(200, 3);

  GaussianProcess one_by_one(3, params), batch(3, params);
  std::vector<std::size_t> counts;
  Eigen::VectorXd means(static_cast<Eigen::Index>(r.values.size()));
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    means[e] = mean(r.values[i]);
    counts.push_back(r.values[i].size());
    one_by_one.add(r.inputs.row(e).transpose(), means[e], counts.back());
  }
  batch.add(r.inputs.row(0).transpose(), means[0], counts[0]);
  batch.addBatch(r.inputs.bottomRows(24), means.tail(24),
                 std::vector<std::size_t>(counts.begin() + 1, counts.end()));
  EXPECT_EQ(one_by_one.size(), 25u);
  EXPECT_EQ(one_by_one.readings(4), counts[4]);
  expectSamePosterior(one_by_one, want, queries, 1e-9);
  expectSamePosterior(batch, want, queries, 1e-9);
}

// Hand-computed: two readings 1 N and 3 N at x = 0 (sigma_exp = 1, sigma_n^2 = 0.1). One
// sample of mean 2 N and noise 0.05: at x = 0 the variance is 1 - 1 / 1.05 and the mean
// m + (2 - m) / 1.05 with m = 2, the mean of the readings.
TEST(RepeatedInputs, TwoReadingsAtOneInputHandComputed) {
  GaussianProcess gp(1);
  gp.add(Eigen::VectorXd::Zero(1), 2.0, 2);
  const Prediction p = gp.predict(Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(p.variance, 1.0 - 1.0 / 1.05, 1e-12);
  EXPECT_NEAR(p.mean, 2.0, 1e-12);
  // A third reading, 8 N: mean 4 N, noise 0.1 / 3.
  gp.setReadings({0}, {3}, {4.0});
  const Prediction q = gp.predict(Eigen::VectorXd::Zero(1));
  EXPECT_NEAR(q.variance, 1.0 - 1.0 / (1.0 + 0.1 / 3.0), 1e-12);
  EXPECT_NEAR(gp.priorMean(), 4.0, 1e-12);
  // Away from the data: m + k (y - m) / (1 + noise) with k = exp(-0.5) at x = 0.5.
  const Prediction far = gp.predict(Eigen::VectorXd::Constant(1, 0.5));
  EXPECT_NEAR(far.variance, 1.0 - std::exp(-1.0) / (1.0 + 0.1 / 3.0), 1e-12);
}

TEST(RepeatedInputs, SetReadingsMatchesTheFactorOfTheModifiedMatrix) {
  std::mt19937 rng(5);
  GaussianProcessParams params;
  Readings r = randomReadings(rng, 30, 2, 1);
  GaussianProcess gp(2, params);
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    gp.add(r.inputs.row(static_cast<Eigen::Index>(i)).transpose(), r.values[i][0]);
  }
  // More readings join samples 3, 17 and 29 (downdates), then sample 17 loses some (an update).
  std::uniform_real_distribution<double> force(0.0, 14.0);
  for (const std::size_t i : {3u, 17u, 29u, 17u}) {
    for (int k = 0; k < 3; ++k) r.values[i].push_back(force(rng));
  }
  gp.setReadings({3, 17, 29}, {r.values[3].size(), r.values[17].size(), r.values[29].size()},
                 {mean(r.values[3]), mean(r.values[17]), mean(r.values[29])});
  r.values[17].resize(2);
  std::vector<GaussianProcess::FactorRotation> rotations;
  gp.setReadings({17}, {2}, {mean(r.values[17])}, &rotations);
  ASSERT_EQ(rotations.size(), 1u);
  EXPECT_EQ(rotations[0].first, 17u);
  EXPECT_EQ(rotations[0].sign, 1.0);  // fewer readings: more noise
  EXPECT_EQ(rotations[0].c.size(), 13u);

  Eigen::MatrixXd A(30, 30);
  gp.kernelMatrix(r.inputs, r.inputs, A);
  for (int i = 0; i < 30; ++i) A(i, i) += params.noise_variance / r.values[i].size();
  const Eigen::MatrixXd want = Eigen::LLT<Eigen::MatrixXd>(A).matrixL();
  const Eigen::MatrixXd got = gp.choleskyLower().triangularView<Eigen::Lower>();
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-12);
  expectSamePosterior(gp, separateSamples(r, params), Eigen::MatrixXd::Random(100, 2), 1e-9);
}

TEST(RepeatedInputs, SetReadingsRefusesBadArgumentsAndLeavesTheModel) {
  GaussianProcess gp(1);
  gp.add(Eigen::VectorXd::Zero(1), 1.0);
  gp.add(Eigen::VectorXd::Ones(1), 2.0);
  const Eigen::MatrixXd L = gp.choleskyLower();
  EXPECT_THROW(gp.setReadings({0}, {0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(gp.setReadings({2}, {2}, {1.0}), std::invalid_argument);
  EXPECT_THROW(gp.setReadings({0, 1}, {2}, {1.0}), std::invalid_argument);
  EXPECT_THROW(gp.setReadings({0}, {2}, {NAN}), std::invalid_argument);
  EXPECT_THROW(gp.add(Eigen::VectorXd::Zero(1), 1.0, 0), std::invalid_argument);
  EXPECT_THROW(gp.addBatch(Eigen::MatrixXd::Zero(2, 1), Eigen::VectorXd::Zero(2), {1}),
               std::invalid_argument);
  EXPECT_EQ(gp.readings(0), 1u);
  EXPECT_EQ(gp.size(), 2u);
  EXPECT_EQ(gp.choleskyLower(), L);
  EXPECT_DOUBLE_EQ(gp.priorMean(), 1.5);
}

// The kept posterior follows the rotations: against a fresh predict after readings join the
// first, a middle and the last sample, with queries across several panels and row blocks.
TEST(RepeatedInputs, PosteriorCacheFollowsSetReadings) {
  std::mt19937 rng(11);
  GaussianProcessParams params;
  const Readings r = randomReadings(rng, 70, 2, 1);
  IncrementalPosterior post(2, params);
  const Eigen::MatrixXd queries = Eigen::MatrixXd::Random(1500, 2);
  for (Eigen::Index q = 0; q < queries.rows(); ++q) post.addQuery(queries.row(q).transpose());
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    post.addSample(r.inputs.row(static_cast<Eigen::Index>(i)).transpose(), r.values[i][0]);
  }
  post.setReadings({0, 35, 69}, {4, 2, 7}, {3.0, 12.5, 0.4});
  post.setReadings({35}, {9}, {6.0});
  post.addSample(Eigen::Vector2d(0.3, -0.2), 5.0, 3);  // V still extends the new factor
  post.setTargets({1}, {13.0});
  EXPECT_EQ(post.gp().readings(69), 7u);
  expectWithinTheFloatBound(post);
}

// Repeated rotations accumulate V's float rounding: 400 joins spread over 300 samples stay
// within the stated bounds of a fresh double predict.
TEST(RepeatedInputs, ManyJoinsStayWithinTheFloatBound) {
  std::mt19937 rng(17);
  GaussianProcessParams params;
  params.lengthscale = 1.0;
  const Readings r = randomReadings(rng, 300, 2, 1);
  IncrementalPosterior post(2, params);
  Eigen::MatrixXd queries = 5.0 * Eigen::MatrixXd::Random(2000, 2);
  post.setQueries(queries);
  for (std::size_t i = 0; i < r.values.size(); ++i) {
    post.addSample(5.0 * r.inputs.row(static_cast<Eigen::Index>(i)).transpose(), r.values[i][0]);
  }
  std::vector<std::vector<double>> values = r.values;
  std::uniform_int_distribution<std::size_t> sample(0, 299);
  std::uniform_real_distribution<double> force(0.0, 14.0);
  for (int join = 0; join < 400; ++join) {
    const std::size_t i = sample(rng);
    values[i].push_back(force(rng));
    post.setReadings({i}, {values[i].size()}, {mean(values[i])});
  }
  expectWithinTheFloatBound(post);
}

Eigen::VectorXd ab(double a, double b) { return Eigen::Vector2d(a, b); }

// Cells that share a snapped descriptor are one GP sample; the predictions are those of one
// sample per cell.
TEST(RepeatedInputs, ForcePredictorTrainsOneSamplePerDescriptorWithTheCellsPosterior) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> colour(0, 11);
  std::uniform_real_distribution<double> force(0.2, 6.0);
  std::vector<Eigen::VectorXd> palette;
  for (int i = 0; i < 12; ++i) palette.push_back(ab(0.37 * i - 2.0, 1.5 - 0.21 * i));
  ForcePredictor one_by_one, burst;
  for (int i = 0; i < 12; ++i) {
    one_by_one.setObstacle({i, 50}, palette[static_cast<std::size_t>(i)] + ab(0.13, 0.05));
    burst.setObstacle({i, 50}, palette[static_cast<std::size_t>(i)] + ab(0.13, 0.05));
  }
  std::vector<ForcePredictor::TrainingUpdate> updates;
  for (int c = 0; c < 300; ++c) {
    updates.push_back({{c, 0}, palette[static_cast<std::size_t>(colour(rng))], force(rng)});
  }
  for (int c = 0; c < 40; ++c) updates.push_back({{c, 0}, ab(9.0, 9.0), force(rng)});  // re-fused
  std::size_t added = 0;
  for (const auto& u : updates)
    added += one_by_one.addOrUpdateTraining(u.cell, u.descriptor, u.force_N);
  EXPECT_EQ(added, 300u);
  for (std::size_t start = 0; start < updates.size(); start += 37) {  // bursts of 37
    const std::vector<ForcePredictor::TrainingUpdate> part(
        updates.begin() + static_cast<std::ptrdiff_t>(start),
        updates.begin() + static_cast<std::ptrdiff_t>(std::min(updates.size(), start + 37)));
    burst.addOrUpdateTraining(part);
  }
  EXPECT_EQ(one_by_one.trainingSize(), 300u);
  EXPECT_EQ(one_by_one.trainingSampleCount(), 12u);
  EXPECT_EQ(one_by_one.gp().size(), 12u);
  EXPECT_EQ(burst.trainingSampleCount(), 12u);

  // Reference: one GP sample per cell, at the cell's snapped descriptor, its final force.
  const std::vector<ForcePredictor::TrainingSample> cells = one_by_one.trainingSet();
  ASSERT_EQ(cells.size(), 300u);
  Eigen::MatrixXd X(300, 2);
  Eigen::VectorXd y(300);
  for (Eigen::Index i = 0; i < 300; ++i) {
    X.row(i) = cells[static_cast<std::size_t>(i)].descriptor.transpose();
    y[i] = cells[static_cast<std::size_t>(i)].force_N;
  }
  GaussianProcess per_cell(2);
  per_cell.fit(X, y);
  for (int i = 0; i < 12; ++i) {
    const ForcePrediction want = [&] {
      const Prediction p = per_cell.predict(palette[static_cast<std::size_t>(i)] + ab(0.13, 0.05));
      ForcePrediction f;
      f.mean_N = p.mean;
      f.variance = p.variance;
      return f;
    }();
    for (const ForcePredictor* p : {&one_by_one, &burst}) {
      const auto got = p->prediction({i, 50});
      ASSERT_TRUE(got);
      EXPECT_NEAR(got->mean_N, want.mean_N, kFloatMeanBound);
      EXPECT_NEAR(got->variance, want.variance, kFloatVarianceBound);
    }
  }
  // The saved training cells rebuild the same GP.
  ForcePredictor rebuilt;
  for (const auto& s : cells) rebuilt.addOrUpdateTraining(s.cell, s.descriptor, s.force_N);
  ASSERT_EQ(rebuilt.gp().size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(rebuilt.gp().readings(i), one_by_one.gp().readings(i));
    EXPECT_NEAR(rebuilt.gp().targets()[static_cast<Eigen::Index>(i)],
                one_by_one.gp().targets()[static_cast<Eigen::Index>(i)], 1e-12);
  }
}

// Finite forces whose mean overflows are refused before anything changes.
TEST(RepeatedInputs, AMeanForceBeyondTheGpBoundIsRefusedAndChangesNothing) {
  ForcePredictor p;
  p.setObstacle({5, 5}, ab(1.0, 1.0));
  p.addOrUpdateTraining({0, 0}, ab(1.0, 1.0), 3.0);
  const double before = p.prediction({5, 5})->mean_N;
  EXPECT_THROW(
      p.addOrUpdateTraining({{{1, 0}, ab(1.0, 1.0), 1e308}, {{2, 0}, ab(1.0, 1.0), 1e308}}),
      std::invalid_argument);
  EXPECT_EQ(p.trainingSize(), 1u);
  EXPECT_EQ(p.gp().readings(0), 1u);
  EXPECT_EQ(p.prediction({5, 5})->mean_N, before);
}

}  // namespace
}  // namespace haptic_exploration
