#include "haptic_exploration/learning/training_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "haptic_exploration/map/geometric_traversability.hpp"

namespace haptic_exploration {
namespace {

const Rgb8 kFloor{150, 150, 145};
const Rgb8 kWood{140, 95, 55};
const Rgb8 kPurple{110, 40, 140};
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 12 x 7 window at origin (0, 0), every cell observed at z = 0 (floor colour) except:
//   - a wall of wood at x = 8, z = 0.5 m, every row;
//   - a hole at (2, 3), z = -0.25 m (deeper than t_trav = 0.12 m).
// p_geom by eq. (5-6) with t_trav = 0.12 m: the wall column and the floor columns x = 7 and
// x = 9 next to it are obstacles (a 0.5 m step), and so are the hole and its eight neighbours
// (a 0.25 m step). The depression test (rise of the 3x3 body above the lowest ground cell of the
// 5x5 neighbourhood < t_trav / 2 = 0.06 m) then marks the hole and its rim (body at 0 m, ground
// at 0 m) but not the wall (0.5 m) nor its feet at x = 7 and x = 9 (their body is the wall).
// The scene's floor regions are 40 cells (left of the wall, around the hole) and 14 (right).
constexpr int kSceneMinGroundCells = 14;

struct Scene {
  GridLayer<float> elevation{CellIndex{0, 0}, 12, 7, 0.0f};
  GridLayer<Rgb8> color{CellIndex{0, 0}, 12, 7, kFloor};
  GridLayer<std::int8_t> geometric;
  GridLayer<std::uint8_t> depression;

  Scene() {
    for (int y = 0; y < 7; ++y) {
      elevation[CellIndex{8, y}] = 0.5f;
      color[CellIndex{8, y}] = kWood;
    }
    elevation[CellIndex{2, 3}] = -0.25f;
    color[CellIndex{2, 3}] = kPurple;
    refresh();
  }
  void refresh() {
    geometric = geometricTraversability(elevation);
    depression = depressionLayer(elevation, geometric, 0.12, kSceneMinGroundCells);
  }
  TrainingMapView view() const { return {elevation, color, geometric, depression}; }
};

// A^AB as the GP stores it: snapped to the predictor's descriptor_quantum (0.01).
Eigen::Vector2d snapped(Rgb8 rgb) {
  const Eigen::Vector2d d = abDescriptor(rgb);
  return (d / 0.01).array().round().matrix() * 0.01;
}

TEST(DepressionLayer, AHoleAndItsRimAreDepressionsAWallAndItsFeetAreNot) {
  const Scene s;
  ASSERT_EQ(s.geometric[(CellIndex{2, 3})], kGeomObstacle);
  ASSERT_EQ(s.geometric[(CellIndex{1, 2})], kGeomObstacle);
  ASSERT_EQ(s.geometric[(CellIndex{7, 3})], kGeomObstacle);
  ASSERT_EQ(s.geometric[(CellIndex{5, 3})], kGeomTraversable);
  EXPECT_EQ(s.depression[(CellIndex{2, 3})], 1);  // the hole: body 0 m, ground 0 m
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) EXPECT_EQ(s.depression[(CellIndex{2 + dx, 3 + dy})], 1);
  }
  for (int y = 0; y < 7; ++y) {
    EXPECT_EQ(s.depression[(CellIndex{7, y})], 0);  // wall foot: body 0.5 m above the floor
    EXPECT_EQ(s.depression[(CellIndex{8, y})], 0);
    EXPECT_EQ(s.depression[(CellIndex{9, y})], 0);
  }
  EXPECT_EQ(s.depression[(CellIndex{5, 3})], 0);  // free cells are never depressions
}

// The rise is compared strictly with t_trav / 2: with t_trav = 0.25 m (0.125 m, exact in
// binary) a body 0.125 m above the floor is an obstacle, one at 0.0625 m a depression.
TEST(DepressionLayer, TheRiseIsComparedStrictlyWithHalfTtrav) {
  GridLayer<float> elevation(CellIndex{0, 0}, 7, 7, 0.0f);
  GridLayer<std::int8_t> geometric(CellIndex{0, 0}, 7, 7, kGeomTraversable);
  geometric[CellIndex{2, 3}] = kGeomObstacle;
  geometric[CellIndex{5, 3}] = kGeomObstacle;
  elevation[CellIndex{1, 3}] = 0.125f;   // body of (2, 3)
  elevation[CellIndex{6, 3}] = 0.0625f;  // body of (5, 3)
  const GridLayer<std::uint8_t> d = depressionLayer(elevation, geometric, 0.25, 16);
  EXPECT_EQ(d[(CellIndex{2, 3})], 0);
  EXPECT_EQ(d[(CellIndex{5, 3})], 1);
}

// An obstacle with no geometrically free cell within its 5x5 neighbourhood has no ground to
// compare with: it is not a depression, however flat.
TEST(DepressionLayer, AnObstacleWithoutFreeGroundNearbyIsNotADepression) {
  GridLayer<float> elevation(CellIndex{0, 0}, 5, 5, 0.0f);
  GridLayer<std::int8_t> geometric(CellIndex{0, 0}, 5, 5, kGeomObstacle);
  const GridLayer<std::uint8_t> d = depressionLayer(elevation, geometric, 0.12);
  EXPECT_EQ(d[(CellIndex{2, 2})], 0);
}

// A 0.5 m block, x in [9, 16], with a 0.2 m dent in its flat top at (12, 3). The dent and its
// rim are p_geom = 0, their bodies no higher than the top around them, but the top (33 free
// cells) is no ground at min_ground_cells = 48, and the floor (56 cells each side) is out of
// their 5x5 reach: no reference, so they stay part of the block, not a hole. With the top
// taken as ground (min_ground_cells = 1) they would be depressions.
TEST(DepressionLayer, AnObstaclesFlatTopIsNoGround) {
  GridLayer<float> elevation(CellIndex{0, 0}, 26, 7, 0.0f);
  for (int y = 0; y < 7; ++y) {
    for (int x = 9; x <= 16; ++x) elevation[CellIndex{x, y}] = 0.5f;
  }
  elevation[CellIndex{12, 3}] = 0.3f;
  const GridLayer<std::int8_t> geometric = geometricTraversability(elevation);
  ASSERT_EQ(geometric[(CellIndex{11, 1})], kGeomTraversable);  // the top
  ASSERT_EQ(geometric[(CellIndex{12, 3})], kGeomObstacle);     // the dent
  ASSERT_EQ(geometric[(CellIndex{11, 3})], kGeomObstacle);     // its rim
  const GridLayer<std::uint8_t> d = depressionLayer(elevation, geometric, 0.12, 48);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(d.data()[i], 0) << "cell " << i;
  const GridLayer<std::uint8_t> top_as_ground = depressionLayer(elevation, geometric, 0.12, 1);
  EXPECT_EQ(top_as_ground[(CellIndex{12, 3})], 1);
  EXPECT_EQ(top_as_ground[(CellIndex{11, 3})], 1);
  EXPECT_EQ(top_as_ground[(CellIndex{9, 3})], 0);  // the block's side: body 0.5 m above the floor
}

TEST(DepressionLayer, BadInputNamesTheArgument) {
  const Scene s;
  try {
    depressionLayer(s.elevation, s.geometric, 0.0);
    FAIL() << "t_trav = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_step_height_m"), std::string::npos) << e.what();
  }
  try {
    depressionLayer(s.elevation, s.geometric, 0.12, 0);
    FAIL() << "min_ground_cells = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_ground_cells"), std::string::npos) << e.what();
  }
  const GridLayer<std::int8_t> other(CellIndex{1, 0}, 12, 7, kGeomTraversable);
  try {
    depressionLayer(s.elevation, other, 0.12);
    FAIL() << "layers over different windows accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("geometric"), std::string::npos) << e.what();
  }
}

// Haptic cells on the wall, on a wall foot, on the floor, on the hole's rim and outside the
// window: only the wall and its foot are apparent obstacles that are no depression.
TEST(TrainingSet, OnlyApparentObstaclesThatAreNoDepressionTrain) {
  const Scene s;
  TrainingSet training;
  ForcePredictor predictor;
  const std::vector<HapticSample> haptic = {{CellIndex{8, 1}, 1.0},    // wall
                                            {CellIndex{7, 5}, 1.5},    // wall foot
                                            {CellIndex{4, 5}, 0.5},    // floor: p_geom = 1
                                            {CellIndex{1, 3}, 3.0},    // rim of the hole
                                            {CellIndex{2, 3}, 3.0},    // the hole
                                            {CellIndex{20, 3}, 1.0}};  // unobserved
  EXPECT_EQ(training.train(s.view(), haptic, predictor), 2u);
  EXPECT_EQ(training.size(), 2u);
  const std::vector<ForcePredictor::TrainingSample> set = predictor.trainingSet();
  ASSERT_EQ(set.size(), 2u);
  // Row-major order: (8, 1) before (7, 5).
  EXPECT_EQ(set[0].cell, (CellIndex{8, 1}));
  EXPECT_EQ(set[1].cell, (CellIndex{7, 5}));
  EXPECT_DOUBLE_EQ(set[0].force_N, 1.0);
  EXPECT_DOUBLE_EQ(set[1].force_N, 1.5);
}

// The training-force clamp: min(F, max_training_force_N), 6.34 N by default; the haptic force
// itself is not touched (the caller keeps it).
TEST(TrainingSet, TargetsAreClampedAtMaxTrainingForce) {
  const Scene s;
  EXPECT_DOUBLE_EQ(TrainingSet().target(100.0), 6.34);
  EXPECT_DOUBLE_EQ(TrainingSet().target(3.0), 3.0);
  TrainingSetParams p;
  p.max_training_force_N = 4.0;
  TrainingSet training(p);
  ForcePredictor predictor;
  training.train(s.view(), {{CellIndex{8, 0}, 40.0}, {CellIndex{8, 2}, 3.5}}, predictor);
  const auto set = predictor.trainingSet();
  ASSERT_EQ(set.size(), 2u);
  EXPECT_DOUBLE_EQ(set[0].force_N, 4.0);
  EXPECT_DOUBLE_EQ(set[1].force_N, 3.5);
}

// A^AB of the tallest cell of the 3x3 neighbourhood: the floor-coloured wall foot at x = 7
// learns (and is predicted with) the wood of the wall at x = 8, not its own floor colour.
TEST(TrainingSet, AWallFootGetsTheColourOfTheTallestCellOfItsNeighbourhood) {
  const Scene s;
  TrainingSet training;
  const auto foot = training.descriptor(s.view(), CellIndex{7, 3});
  ASSERT_TRUE(foot.has_value());
  EXPECT_TRUE(foot->isApprox(abDescriptor(kWood))) << foot->transpose();
  EXPECT_FALSE(foot->isApprox(abDescriptor(kFloor)));
  ForcePredictor predictor;
  training.train(s.view(), {{CellIndex{7, 3}, 1.0}}, predictor);
  ASSERT_EQ(predictor.trainingSize(), 1u);
  EXPECT_TRUE(predictor.trainingSet()[0].descriptor.isApprox(snapped(kWood), 1e-12));
}

// Two cells of equal height in the 3x3: the first in row-major order (y, then x) gives the
// colour. Unobserved cells never do.
TEST(TrainingSet, TiesGoToTheFirstTallestCellInRowMajorOrder) {
  Scene s;
  s.elevation[CellIndex{4, 2}] = 0.3f;  // row y = 2: first
  s.color[CellIndex{4, 2}] = kPurple;
  s.elevation[CellIndex{3, 4}] = 0.3f;  // row y = 4
  s.color[CellIndex{3, 4}] = kWood;
  s.elevation[CellIndex{5, 4}] = kNaN;  // unobserved, colour ignored
  s.color[CellIndex{5, 4}] = Rgb8{0, 255, 0};
  s.refresh();
  const auto d = TrainingSet().descriptor(s.view(), CellIndex{4, 3});
  ASSERT_TRUE(d.has_value());
  EXPECT_TRUE(d->isApprox(abDescriptor(kPurple))) << d->transpose();
  EXPECT_FALSE(TrainingSet().descriptor(s.view(), CellIndex{30, 30}).has_value());
}

// A cell that is not an apparent obstacle yet (its taller neighbour unseen) trains once the
// neighbour is seen; a learnt cell is updated only when its target changes, and keeps its
// descriptor.
TEST(TrainingSet, UntrainedCellsAreRetriedAndLearntOnesUpdateOnlyOnANewTarget) {
  // (9, 6), in the top row next to the wall, with the wall's cells (8, 5) and (8, 6) not seen
  // yet: its observed neighbours are all floor, so it is free and does not train.
  Scene s;
  s.elevation[CellIndex{8, 5}] = kNaN;
  s.elevation[CellIndex{8, 6}] = kNaN;
  s.refresh();
  ASSERT_EQ(s.geometric[(CellIndex{9, 6})], kGeomTraversable);
  TrainingSet training;
  ForcePredictor predictor;
  std::vector<HapticSample> haptic = {{CellIndex{9, 6}, 1.0}};
  EXPECT_EQ(training.train(s.view(), haptic, predictor), 0u);
  s.elevation[CellIndex{8, 5}] = 0.5f;
  s.elevation[CellIndex{8, 6}] = 0.5f;
  s.refresh();
  EXPECT_EQ(training.train(s.view(), haptic, predictor), 1u);  // retried: now an obstacle
  EXPECT_EQ(training.train(s.view(), haptic, predictor), 0u);  // same target: nothing to do
  haptic[0].force_N = 1.2;
  EXPECT_EQ(training.train(s.view(), haptic, predictor), 1u);  // re-fused force: updated
  ASSERT_EQ(predictor.trainingSize(), 1u);
  EXPECT_DOUBLE_EQ(predictor.trainingSet()[0].force_N, 1.2);
  EXPECT_TRUE(predictor.trainingSet()[0].descriptor.isApprox(snapped(kWood), 1e-12));
  // Above the clamp, 10 N and 20 N are the same target: the second is no update.
  haptic[0].force_N = 10.0;
  EXPECT_EQ(training.train(s.view(), haptic, predictor), 1u);
  haptic[0].force_N = 20.0;
  EXPECT_EQ(training.train(s.view(), haptic, predictor), 0u);
  EXPECT_DOUBLE_EQ(predictor.trainingSet()[0].force_N, 6.34);
  // restore() takes the learnt targets from a predictor rebuilt elsewhere; clear() forgets.
  TrainingSet restored;
  restored.restore(predictor);
  EXPECT_EQ(restored.size(), 1u);
  EXPECT_EQ(restored.train(s.view(), haptic, predictor), 0u);
  restored.clear();
  EXPECT_EQ(restored.size(), 0u);
}

// The predicted set: every apparent obstacle that is no depression, row-major, each with its
// body's descriptor; update() hands it to the predictor.
TEST(TrainingSet, ObstacleCellsAreTheApparentObstaclesWithoutDepressions) {
  const Scene s;
  TrainingSet training;
  const auto cells = training.obstacleCells(s.view());
  ASSERT_EQ(cells.size(), 21u);  // x = 7, 8, 9 in 7 rows; the hole's 9 cells are depressions
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_TRUE(cells[i].first.x >= 7 && cells[i].first.x <= 9);
    EXPECT_TRUE(cells[i].second.isApprox(abDescriptor(kWood)));
    if (i > 0) {
      EXPECT_TRUE(cells[i - 1].first < cells[i].first);
    }
  }
  ForcePredictor predictor;
  EXPECT_EQ(training.update(s.view(), {{CellIndex{8, 3}, 1.0}}, predictor), 1u);
  EXPECT_EQ(predictor.obstacleCount(), 21u);
  EXPECT_FALSE(predictor.prediction(CellIndex{2, 3}).has_value());  // depression: none
  const auto wall = predictor.prediction(CellIndex{8, 0});
  ASSERT_TRUE(wall.has_value());
  EXPECT_FALSE(wall->from_haptics);
  // One sample, one query at the same snapped descriptor: the GP posterior mean is the prior
  // mean m = 1 plus k (k + sigma_n^2)^-1 (y - m) = 1 + 0 = 1 N.
  EXPECT_NEAR(wall->mean_N, 1.0, 1e-12);
  // Variance sigma_exp^2 - sigma_exp^4 / (sigma_exp^2 + sigma_n^2) = 1 - 1 / 1.1.
  EXPECT_NEAR(wall->variance, 1.0 - 1.0 / 1.1, 1e-12);
}

// A^hist: the histogram of the observed cells of the r_hist disc, as histogramDescriptor.
TEST(TrainingSet, HistogramDescriptorIsTheDiscHistogramOfObservedCells) {
  Scene s;
  s.elevation[CellIndex{7, 2}] = kNaN;  // unobserved: does not vote
  s.refresh();
  TrainingSetParams p;
  p.descriptor = DescriptorKind::kHistogram;
  const auto d = TrainingSet(p).descriptor(s.view(), CellIndex{8, 3});
  ASSERT_TRUE(d.has_value());
  GridLayer<std::uint8_t> observed(CellIndex{0, 0}, 12, 7, 1);
  observed[CellIndex{7, 2}] = 0;
  const auto expected = histogramDescriptor(s.color, observed, CellIndex{8, 3}, p.histogram);
  ASSERT_TRUE(expected.has_value());
  EXPECT_TRUE(d->isApprox(Eigen::VectorXd(*expected)));
}

TEST(TrainingSet, BadInputNamesTheArgument) {
  auto expectThrowNaming = [](auto&& f, const std::string& name) {
    try {
      f();
      ADD_FAILURE() << "accepted, expected an error naming " << name;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  TrainingSetParams bad;
  bad.max_training_force_N = std::nan("");
  expectThrowNaming([&] { TrainingSet t(bad); }, "max_training_force_N");
  bad = {};
  bad.histogram.radius_m = -1.0;
  expectThrowNaming([&] { TrainingSet t(bad); }, "radius_m");

  const Scene s;
  TrainingSet training;
  ForcePredictor predictor;
  expectThrowNaming(
      [&] {
        training.train(s.view(), {{CellIndex{8, 1}, std::nan("")}}, predictor);
      },
      "haptic_cells");
  expectThrowNaming(
      [&] {
        training.train(s.view(), {{CellIndex{8, 1}, 1.0}, {CellIndex{8, 1}, 2.0}}, predictor);
      },
      "appears twice");
  EXPECT_EQ(predictor.trainingSize(), 0u);  // nothing trained
  ForcePredictor histogram_predictor(ForcePredictorParams::histogram());
  expectThrowNaming([&] { training.train(s.view(), {}, histogram_predictor); }, "predictor");
  const GridLayer<Rgb8> small(CellIndex{0, 0}, 3, 3);
  const TrainingMapView mismatched{s.elevation, small, s.geometric, s.depression};
  expectThrowNaming([&] { training.obstacleCells(mismatched); }, "map.color");
}

}  // namespace
}  // namespace haptic_exploration
