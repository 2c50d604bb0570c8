#include "haptic_exploration/exploration/goal_clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace haptic_exploration {
namespace {

GoalClusteringParams params() {
  GoalClusteringParams p;  // Table 3: d_cl = 1 m, n_cl_thr = 10, d_nu = 0.05 m
  return p;
}

std::vector<CellIndex> block(int x0, int y0, int w, int h) {
  std::vector<CellIndex> cells;
  for (int y = y0; y < y0 + h; ++y) {
    for (int x = x0; x < x0 + w; ++x) cells.push_back({x, y});
  }
  return cells;
}

TEST(ClusterGoals, TwoDistantBlobsGiveTwoClustersWithCentralRepresentatives) {
  std::vector<CellIndex> cells = block(0, 0, 5, 5);        // 25 cells around (2, 2)
  const std::vector<CellIndex> far = block(100, 0, 3, 5);  // 15 cells around (101, 2), 5 m away
  cells.insert(cells.end(), far.begin(), far.end());
  const std::vector<GoalCluster> clusters = clusterGoals(cells, params());
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].representative, (CellIndex{2, 2}));
  EXPECT_EQ(clusters[0].size, 25u);
  EXPECT_EQ(clusters[1].representative, (CellIndex{101, 2}));
  EXPECT_EQ(clusters[1].size, 15u);
  EXPECT_DOUBLE_EQ(clusters[1].mean_x, 101.0);
}

TEST(ClusterGoals, ResultDoesNotDependOnTheInputOrder) {
  std::mt19937 rng(42);
  std::vector<CellIndex> cells;
  std::uniform_int_distribution<int> coord(0, 199);
  for (int i = 0; i < 3000; ++i) cells.push_back({coord(rng), coord(rng)});
  const std::vector<GoalCluster> reference = clusterGoals(cells, params());
  ASSERT_FALSE(reference.empty());
  for (int trial = 0; trial < 3; ++trial) {
    std::shuffle(cells.begin(), cells.end(), rng);
    std::vector<CellIndex> with_duplicates = cells;
    with_duplicates.insert(with_duplicates.end(), cells.begin(), cells.begin() + 100);
    const std::vector<GoalCluster> again = clusterGoals(with_duplicates, params());
    ASSERT_EQ(again.size(), reference.size());
    for (std::size_t i = 0; i < again.size(); ++i) {
      EXPECT_EQ(again[i].representative, reference[i].representative);
      EXPECT_EQ(again[i].size, reference[i].size);
    }
  }
}

TEST(ClusterGoals, KeepsOnlyClustersLargerThanTheThresholdAsAlgorithm1Line15) {
  GoalClusteringParams p = params();
  // Exactly n_cl_thr = 10 cells: dropped (|A_i| > n_cl_thr is required).
  EXPECT_TRUE(clusterGoals(block(0, 0, 5, 2), p).empty());
  // 11 cells: kept.
  std::vector<CellIndex> eleven = block(0, 0, 5, 2);
  eleven.push_back({0, 2});
  EXPECT_EQ(clusterGoals(eleven, p).size(), 1u);
  p.min_cluster_size = 0;
  EXPECT_EQ(clusterGoals(std::vector<CellIndex>{{3, 3}}, p).size(), 1u);
}

TEST(ClusterGoals, ALineSplitsWhereTheNextCellIsAClusterRadiusFromTheMean) {
  // Cells 0.05 m apart on a line, d_cl = 20 cells: the next cell after an n-cell segment is
  // (n + 1) / 2 cells from the segment's mean and joins while that is < 20, so segments hold 39
  // cells; 400 = 10 * 39 + 10.
  GoalClusteringParams p = params();
  p.min_cluster_size = 0;
  const std::vector<GoalCluster> clusters = clusterGoals(block(0, 0, 400, 1), p);
  ASSERT_EQ(clusters.size(), 11u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(clusters[i].size, 39u);
    EXPECT_EQ(clusters[i].representative, (CellIndex{static_cast<int>(39 * i + 19), 0}));
  }
  EXPECT_EQ(clusters[10].size, 10u);
  // With Table 3's n_cl_thr = 10 the 10-cell tail is dropped.
  EXPECT_EQ(clusterGoals(block(0, 0, 400, 1), params()).size(), 10u);
}

TEST(ClusterGoals, FromLayerUsesPositiveCellsOnly) {
  GridLayer<float> gain({-10, -10}, 30, 30, 0.f);
  for (int y = -5; y < 0; ++y) {
    for (int x = -5; x < 0; ++x) gain[CellIndex{x, y}] = 0.5f;
  }
  gain[CellIndex{15, 15}] = -1.f;
  const std::vector<GoalCluster> clusters = clusterGoals(gain, params());
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].representative, (CellIndex{-3, -3}));
  EXPECT_TRUE(clusterGoals(GridLayer<float>(), params()).empty());
}

TEST(GoalClusteringParams, ValidationNamesTheField) {
  GoalClusteringParams p;
  p.cluster_radius_m = 0.0;
  EXPECT_NE(p.validate().find("cluster_radius_m"), std::string::npos);
  EXPECT_THROW(clusterGoals(std::vector<CellIndex>{}, p), std::invalid_argument);
  p = GoalClusteringParams{};
  p.min_cluster_size = -1;
  EXPECT_NE(p.validate().find("min_cluster_size"), std::string::npos);
}

}  // namespace
}  // namespace haptic_exploration
