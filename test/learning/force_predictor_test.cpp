#include "haptic_exploration/learning/force_predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

#include "haptic_exploration/haptic/haptic_map.hpp"
#include "haptic_exploration/learning/incremental_posterior.hpp"

namespace haptic_exploration {
namespace {

Eigen::VectorXd ab(double a, double b) { return Eigen::Vector2d(a, b); }

TEST(ForcePredictor, BeforeLearningEveryObstacleIsUntraversable) {
  ForcePredictor p;
  p.setObstacle({0, 0}, ab(0.0, 0.0));
  p.setObstacle({1, 0}, ab(3.0, -3.0));
  EXPECT_FALSE(p.learned());
  int seen = 0;
  p.forEachPrediction([&](CellIndex, const ForcePrediction& f) {
    ++seen;
    EXPECT_FALSE(f.traversable);
    EXPECT_FALSE(f.from_haptics);
    EXPECT_NEAR(f.entropy_nat, 1.418939, 1e-6);  // prior: sigma_exp = 1
  });
  EXPECT_EQ(seen, 2);
  EXPECT_FALSE(p.prediction({5, 5}).has_value());
}

TEST(ForcePredictor, LearnsTraversableFabricAndRigidWood) {
  ForcePredictor p;
  const Eigen::VectorXd fabric = ab(3.8, -3.5), wood = ab(1.5, 2.8), wall = ab(0.0, 0.0);
  for (int i = 0; i < 5; ++i) {
    p.setObstacle({i, 0}, fabric);
    p.setObstacle({i, 1}, wood);
    p.setObstacle({i, 2}, wall);
  }
  EXPECT_EQ(p.distinctDescriptorCount(), 3u);
  for (int k = 0; k < 4; ++k) p.addOrUpdateTraining({100 + k, 0}, fabric, 1.1);
  for (int k = 0; k < 4; ++k) p.addOrUpdateTraining({100 + k, 1}, wood, 13.0);
  ASSERT_TRUE(p.learned());
  const auto f = p.prediction({2, 0});
  const auto w = p.prediction({2, 1});
  const auto u = p.prediction({2, 2});
  ASSERT_TRUE(f && w && u);
  EXPECT_TRUE(f->traversable);
  EXPECT_LT(f->entropy_nat, 0.26);  // known
  EXPECT_FALSE(w->traversable);
  EXPECT_LT(w->entropy_nat, 0.26);
  EXPECT_GT(u->entropy_nat, 1.0);  // the wall has not been touched: uncertain
  EXPECT_NEAR(u->mean_N, (4 * 1.1 + 4 * 13.0) / 8.0, 0.5);  // ~ the training mean far away
  const auto h = p.prediction({100, 0});                    // haptic ground truth
  ASSERT_TRUE(h);
  EXPECT_TRUE(h->from_haptics);
  EXPECT_EQ(h->variance, 0.0);
  EXPECT_DOUBLE_EQ(h->mean_N, 1.1);
  EXPECT_TRUE(std::isinf(h->entropy_nat));
}

TEST(ForcePredictor, IncrementalPredictionsEqualAFreshGpAfterEveryChange) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-4.0, 4.0), force(0.5, 14.0);
  ForcePredictor p;
  std::map<CellIndex, Eigen::VectorXd> obstacles;
  for (int i = 0; i < 300; ++i) {
    const CellIndex c{i % 20, i / 20};
    // descriptors on a coarse grid so many cells share one
    obstacles[c] = ab(std::round(u(rng)), std::round(u(rng)));
    p.setObstacle(c, obstacles[c]);
  }
  EXPECT_LT(p.distinctDescriptorCount(), 82u);
  Eigen::MatrixXd X(0, 2);
  std::vector<double> y;
  GaussianProcess reference(2);
  for (int step = 0; step < 40; ++step) {
    const Eigen::VectorXd d = ab(u(rng), u(rng));
    const double f = force(rng);
    p.addOrUpdateTraining({1000 + step, 0}, d, f);
    Eigen::VectorXd snapped = (d / 0.01).array().round() * 0.01;
    reference.add(snapped, f);
    if (step % 7 == 3) {  // a re-fused force of an older cell
      const double f2 = force(rng);
      p.addOrUpdateTraining({1000 + step / 2, 0}, d, f2);
      reference.setTarget(static_cast<std::size_t>(step / 2), f2);
    }
    if (step % 5 == 0) {  // the map changes too
      const CellIndex c{step % 20, 3};
      obstacles[c] = ab(u(rng), u(rng));
      p.setObstacle(c, obstacles[c]);
      p.removeObstacle({step % 20, 7});
      obstacles.erase({step % 20, 7});
    }
    double worst_mean = 0.0, worst_var = 0.0;
    for (const auto& [c, desc] : obstacles) {
      const auto got = p.prediction(c);
      ASSERT_TRUE(got);
      const Prediction want = reference.predict((desc / 0.01).array().round() * 0.01);
      worst_mean = std::max(worst_mean, std::abs(got->mean_N - want.mean));
      worst_var = std::max(worst_var, std::abs(got->variance - want.variance));
      EXPECT_EQ(got->traversable, want.mean <= 2.0);
    }
    // The posterior keeps V in float (incremental_posterior.hpp): its stated bounds.
    ASSERT_LT(worst_mean, IncrementalPosterior::kMeanErrorBound_N) << "step " << step;
    ASSERT_LT(worst_var, IncrementalPosterior::kVarianceErrorBound_N2) << "step " << step;
  }
  EXPECT_EQ(p.obstacleCount(), obstacles.size());
}

// A haptic burst through the batch call equals the same cells one call each: new cells, a cell
// twice in the burst (its last force counts), re-fused forces of learnt cells and an unchanged
// one, within the float path's bound; the entropies follow eq. (13) of the kept variance.
TEST(ForcePredictor, HapticBurstEqualsOneCallPerCell) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-4.0, 4.0), force(0.5, 14.0);
  ForcePredictor burst, one;
  for (int i = 0; i < 300; ++i) {
    const Eigen::VectorXd d = ab(std::round(u(rng)), std::round(u(rng)));
    burst.setObstacle({i % 20, i / 20}, d);
    one.setObstacle({i % 20, i / 20}, d);
  }
  int next = 0;
  for (const int k : {1, 7, 3, 12}) {
    std::vector<ForcePredictor::TrainingUpdate> updates;
    for (int j = 0; j < k; ++j)
      updates.push_back({{100 + next++, 0}, ab(u(rng), u(rng)), force(rng)});
    if (next > 8) {
      updates.push_back({{100, 0}, ab(0.0, 0.0), force(rng)});  // re-fused: a target change
      updates.push_back({{101, 0}, ab(0.0, 0.0), 1e9});         // overridden below
      updates.push_back({{101, 0}, ab(0.0, 0.0), force(rng)});
      updates.push_back({updates[0].cell, ab(0.0, 0.0), 3.0});  // new in this burst, twice
    }
    std::size_t added = 0;
    for (const auto& up : updates)
      added += one.addOrUpdateTraining(up.cell, up.descriptor, up.force_N);
    EXPECT_EQ(burst.addOrUpdateTraining(updates), added);
    ASSERT_EQ(burst.trainingSize(), one.trainingSize());
    for (int i = 0; i < 300; ++i) {
      const auto a = burst.prediction({i % 20, i / 20});
      const auto b = one.prediction({i % 20, i / 20});
      ASSERT_TRUE(a && b);
      EXPECT_NEAR(a->mean_N, b->mean_N, IncrementalPosterior::kMeanErrorBound_N);
      EXPECT_NEAR(a->variance, b->variance, IncrementalPosterior::kVarianceErrorBound_N2);
      EXPECT_NEAR(a->entropy_nat, (Prediction{a->mean_N, a->variance}.entropy()), 1e-12);
      EXPECT_EQ(a->traversable, a->mean_N <= 2.0);
    }
    for (const auto& up : updates) {
      EXPECT_EQ(burst.prediction(up.cell)->mean_N, one.prediction(up.cell)->mean_N);
    }
  }
  // A caller mistake anywhere in the burst changes nothing.
  const std::size_t n = burst.trainingSize();
  EXPECT_THROW(burst.addOrUpdateTraining({{{900, 0}, ab(1.0, 1.0), 2.0},
                                          {{901, 0}, Eigen::Vector3d(1.0, 1.0, 1.0), 2.0}}),
               std::invalid_argument);
  EXPECT_THROW(burst.addOrUpdateTraining({{{902, 0}, ab(1.0, 1.0), NAN}}), std::invalid_argument);
  EXPECT_EQ(burst.trainingSize(), n);
  EXPECT_FALSE(burst.prediction({900, 0}));
}

// The regime of the ForcePredictor benchmark: ~2,000 distinct A^AB descriptors (a 61 x 61 grid
// of step 2/11) and 1,100 training cells drawn from them, every shared prediction refreshed
// 1,100 times; all of them stay within the float path's stated bound of a fresh GP predict.
TEST(ForcePredictor, PredictionsStayWithinTheFloatBoundAtElevenHundredTrainingCells) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> grid(-30, 30);
  std::uniform_real_distribution<double> force(0.0, 14.0);
  std::vector<Eigen::VectorXd> palette;
  for (int i = 0; i < 3000; ++i) palette.push_back(ab(grid(rng) / 5.5, grid(rng) / 5.5));
  std::uniform_int_distribution<std::size_t> pick(0, palette.size() - 1);
  ForcePredictor p;
  p.reserve(2100, 1100);
  for (std::size_t i = 0; i < palette.size(); ++i) {
    p.setObstacle({static_cast<int>(i % 100), static_cast<int>(i / 100)}, palette[i]);
  }
  EXPECT_GT(p.distinctDescriptorCount(), 1900u);
  for (int i = 0; i < 1100; ++i) p.addOrUpdateTraining({-1 - i, 0}, palette[pick(rng)], force(rng));
  double worst_mean = 0.0, worst_var = 0.0;
  for (std::size_t i = 0; i < palette.size(); i += 3) {  // each fresh predict costs O(n^2)
    const auto got = p.prediction({static_cast<int>(i % 100), static_cast<int>(i / 100)});
    ASSERT_TRUE(got);
    const ForcePrediction want = p.predict(palette[i]);
    worst_mean = std::max(worst_mean, std::abs(got->mean_N - want.mean_N));
    worst_var = std::max(worst_var, std::abs(got->variance - want.variance));
  }
  EXPECT_LT(worst_mean, IncrementalPosterior::kMeanErrorBound_N);  // the float path's bounds
  EXPECT_LT(worst_var, IncrementalPosterior::kVarianceErrorBound_N2);
}

TEST(ForcePredictor, CellsSharingADescriptorShareOneQuery) {
  ForcePredictor p;
  for (int i = 0; i < 1000; ++i) p.setObstacle({i, 0}, ab(1.0 + 0.001 * (i % 3), 2.0));
  EXPECT_EQ(p.obstacleCount(), 1000u);
  EXPECT_EQ(p.distinctDescriptorCount(), 1u);  // within the 0.01 quantum
  for (int i = 0; i < 999; ++i) p.removeObstacle({i, 0});
  EXPECT_EQ(p.distinctDescriptorCount(), 1u);
  p.removeObstacle({999, 0});
  EXPECT_EQ(p.distinctDescriptorCount(), 0u);
}

TEST(ForcePredictor, TrainingFollowsTheHapticMapForObstacleCellsOnly) {
  HapticMap map;
  ForcePredictor p;
  // Cells x >= 10 are apparent obstacles with fabric colour; x < 10 is floor.
  auto is_obstacle = [](CellIndex c) { return c.x >= 10; };
  auto descriptor = [](CellIndex) -> std::optional<Eigen::VectorXd> { return ab(3.8, -3.5); };
  auto force = [&](CellIndex c) { return map.find(c)->force_N; };
  for (int x = 8; x <= 12; ++x) map.addCellReading({x, 0}, 1.2, 0.0);
  EXPECT_EQ(p.updateTraining(map.takeChangedCells(), is_obstacle, descriptor, force), 3u);
  EXPECT_EQ(p.trainingSize(), 3u);
  // One descriptor: the three cells are one GP sample of three readings.
  ASSERT_EQ(p.gp().size(), 1u);
  EXPECT_EQ(p.trainingSampleCount(), 1u);
  EXPECT_EQ(p.gp().readings(0), 3u);
  map.addCellReading({11, 0}, 3.0, 0.1);  // re-fused: the sample's mean changes, no new sample
  p.updateTraining(map.takeChangedCells(), is_obstacle, descriptor, force);
  EXPECT_EQ(p.trainingSize(), 3u);
  ASSERT_EQ(p.gp().size(), 1u);
  const double mean =
      (map.find({10, 0})->force_N + map.find({11, 0})->force_N + map.find({12, 0})->force_N) / 3.0;
  EXPECT_DOUBLE_EQ(p.gp().targets()[0], mean);
  EXPECT_EQ(p.prediction({11, 0})->mean_N, map.find({11, 0})->force_N);  // its own haptic truth
}

TEST(ForcePredictor, HistogramDefaultsAndBadInput) {
  const ForcePredictorParams hist = ForcePredictorParams::histogram();
  EXPECT_EQ(hist.descriptorDim(), 8);
  EXPECT_DOUBLE_EQ(hist.gp.lengthscale, 0.4);
  ForcePredictor p(hist);
  EXPECT_THROW(p.setObstacle({0, 0}, ab(0, 0)), std::invalid_argument);
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(8);
  bad[3] = NAN;
  EXPECT_THROW(p.setObstacle({0, 0}, bad), std::invalid_argument);
  EXPECT_THROW(p.addOrUpdateTraining({0, 0}, Eigen::VectorXd::Zero(8), NAN), std::invalid_argument);
  ForcePredictorParams q;
  q.descriptor_quantum = 0.0;
  EXPECT_THROW(ForcePredictor{q}, std::invalid_argument);
}

TEST(ForcePredictor, RaisingFtravFlipsAKeptPredictionAndKeepsTheTrainingSet) {
  ForcePredictor p;
  // One sample of 3 N: the prior mean is the training mean (Table 5), so a cell with the very
  // same descriptor predicts mu_F = 3 N exactly; with F_trav = 2 N that is untraversable.
  p.addOrUpdateTraining({0, 0}, ab(1.0, 1.0), 3.0);
  p.setObstacle({5, 5}, ab(1.0, 1.0));
  ASSERT_NEAR(p.prediction({5, 5})->mean_N, 3.0, 1e-12);
  EXPECT_FALSE(p.prediction({5, 5})->traversable);
  EXPECT_FALSE(p.prediction({0, 0})->traversable);  // haptic truth: 3 N > F_trav
  const double variance = p.prediction({5, 5})->variance;
  p.setThresholds(3.5, 0.5);
  EXPECT_TRUE(p.prediction({5, 5})->traversable);
  EXPECT_TRUE(p.prediction({0, 0})->traversable);
  EXPECT_EQ(p.prediction({5, 5})->variance, variance);  // the posterior did not move
  EXPECT_EQ(p.trainingSize(), 1u);
  EXPECT_EQ(p.params().traversable_force_N, 3.5);
  EXPECT_EQ(p.params().entropy_threshold_nat, 0.5);
}

TEST(ForcePredictor, InvalidThresholdsNameTheFieldAndChangeNothing) {
  ForcePredictor p;
  p.addOrUpdateTraining({0, 0}, ab(1.0, 1.0), 3.0);
  try {
    p.setThresholds(-1.0, 0.26);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("traversable_force_N"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.setThresholds(2.0, std::nan("")), std::invalid_argument);
  EXPECT_EQ(p.params().traversable_force_N, 2.0);
  EXPECT_EQ(p.params().entropy_threshold_nat, 0.26);
}

TEST(ForcePredictor, TrainingSetInGpOrderRebuildsTheSamePredictions) {
  ForcePredictor p;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int i = 0; i < 20; ++i) p.addOrUpdateTraining({i, 0}, ab(u(rng), u(rng)), 0.5 + 0.2 * i);
  p.addOrUpdateTraining({3, 0}, ab(0.0, 0.0), 9.0);  // a re-fused force: target only
  const std::vector<ForcePredictor::TrainingSample> set = p.trainingSet();
  ASSERT_EQ(set.size(), 20u);
  EXPECT_EQ(set[3].cell, (CellIndex{3, 0}));
  EXPECT_EQ(set[3].force_N, 9.0);
  ForcePredictor q;
  for (const auto& s : set) q.addOrUpdateTraining(s.cell, s.descriptor, s.force_N);
  for (int i = 0; i < 10; ++i) {
    const Eigen::VectorXd d = ab(u(rng), u(rng));
    const ForcePrediction a = p.predict(d), b = q.predict(d);
    EXPECT_NEAR(a.mean_N, b.mean_N, 1e-12);
    EXPECT_NEAR(a.variance, b.variance, 1e-12);
  }
  const std::vector<ForcePredictor::TrainingSample> again = q.trainingSet();
  for (std::size_t i = 0; i < set.size(); ++i) {
    EXPECT_EQ(again[i].cell, set[i].cell);
    EXPECT_EQ(again[i].descriptor, set[i].descriptor);  // snapped inputs snap to themselves
    EXPECT_EQ(again[i].force_N, set[i].force_N);
  }
}

}  // namespace
}  // namespace haptic_exploration
