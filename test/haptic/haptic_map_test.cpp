#include "haptic_exploration/haptic/haptic_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace haptic_exploration {
namespace {

Eigen::Isometry3d pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, 0.1;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

TEST(HapticMap, BumperFacingXCoversAColumnOfCellsAcrossItsWidth) {
  HapticMap map;
  // Front edge at x = 1.02, from y = 0.26 - 0.15 = 0.11 to 0.41: cells x = 20, y = 2..8.
  const auto cells = map.bumperCells(pose(1.02, 0.26, 0.0));
  ASSERT_EQ(cells.size(), 7u);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(cells[i], (CellIndex{20, 2 + static_cast<int>(i)}));
  }
  EXPECT_EQ(map.addReading(pose(1.02, 0.26, 0.0), 5.0, 0.0), 7u);
  EXPECT_EQ(map.size(), 7u);
  ASSERT_NE(map.find({20, 5}), nullptr);
  EXPECT_DOUBLE_EQ(map.find({20, 5})->force_N, 5.0);
  EXPECT_EQ(map.find({21, 5}), nullptr);
}

TEST(HapticMap, DiagonalBumperCellsAreConnectedAndCoverTheSegment) {
  HapticMap map;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-3.0, 3.0), yaw(-M_PI, M_PI);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d T = pose(u(rng), u(rng), yaw(rng));
    const auto cells = map.bumperCells(T);
    for (std::size_t i = 1; i < cells.size(); ++i) {  // 4-connected chain, no repeats
      EXPECT_EQ(std::abs(cells[i].x - cells[i - 1].x) + std::abs(cells[i].y - cells[i - 1].y), 1);
    }
    std::set<CellIndex> set(cells.begin(), cells.end());
    EXPECT_EQ(set.size(), cells.size());
    // dense samples along the edge all fall into returned cells
    for (int j = 0; j <= 100; ++j) {
      const Eigen::Vector3d p = T * Eigen::Vector3d(0.0, -0.15 + 0.3 * j / 100.0, 0.0);
      const CellIndex c = map.cellAt(p.x(), p.y());
      EXPECT_TRUE(set.count(c)) << "trial " << trial << " sample " << j;
    }
  }
}

TEST(HapticMap, RepeatedReadingsFuseByEq9AndGiveEq2Traversability) {
  HapticMap map;
  const Eigen::Isometry3d T = pose(0.51, 0.52, M_PI / 2);
  for (int k = 0; k < 10; ++k) map.addReading(T, 1.5, 0.01 * k);
  const CellIndex c = map.cellAt(0.51, 0.52);
  ASSERT_NE(map.find(c), nullptr);
  EXPECT_EQ(map.find(c)->measurements, 10u);
  EXPECT_NEAR(map.find(c)->variance, 1.0 / (1.0 + 10 / 0.01), 1e-15);
  EXPECT_DOUBLE_EQ(map.find(c)->last_stamp_s, 0.09);
  EXPECT_EQ(map.traversable(c), std::optional<bool>(true));
  for (int k = 0; k < 200; ++k) map.addReading(T, 2.5, 1.0);
  EXPECT_EQ(map.traversable(c), std::optional<bool>(false));  // F > F_trav = 2 N
  EXPECT_EQ(map.traversable({100, 100}), std::nullopt);
  map.addCellReading({100, 100}, 2.0, 0.0);
  EXPECT_EQ(map.traversable({100, 100}), std::optional<bool>(true));  // F == F_trav passes
}

TEST(HapticMap, ChangedCellsAreReportedOnceUntilTaken) {
  HapticMap map;
  map.addReading(pose(0.0, 0.0, 0.0), 3.0, 0.0);
  map.addReading(pose(0.0, 0.0, 0.0), 3.0, 0.1);
  auto changed = map.takeChangedCells();
  EXPECT_EQ(changed.size(), map.size());
  EXPECT_TRUE(map.takeChangedCells().empty());
  map.addCellReading(changed[2], 1.0, 0.2);
  changed = map.takeChangedCells();
  ASSERT_EQ(changed.size(), 1u);
}

TEST(HapticMap, BadReadingsThrowAndLeaveTheMapUnchanged) {
  HapticMap map;
  Eigen::Isometry3d T = pose(0.0, 0.0, 0.0);
  EXPECT_THROW(map.addReading(T, std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(map.addReading(T, -1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(map.addReading(T, 1.0, std::nan("")), std::invalid_argument);
  T.translation().x() = std::nan("");
  EXPECT_THROW(map.addReading(T, 1.0, 0.0), std::invalid_argument);
  EXPECT_EQ(map.size(), 0u);
  HapticMapParams bad;
  bad.cell_size_m = 0.0;
  EXPECT_THROW(HapticMap{bad}, std::invalid_argument);
}

TEST(HapticMap, AForceBeyondTheFormatsRangeIsRefusedAtInput) {
  // 1e308 is finite, but eq. (9)'s weighted sum of two such forces overflows to Inf: a cell the
  // haptic file could not hold. Refused when it arrives, naming the bound.
  HapticMap map;
  try {
    map.addCellReading({0, 0}, 1e308, 0.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kMaxHapticForce_N"), std::string::npos) << e.what();
  }
  EXPECT_THROW(map.addReading(pose(0, 0, 0), kMaxHapticForce_N * 2, 0.0), std::invalid_argument);
  EXPECT_EQ(map.size(), 0u);
  // At the bound: fused, saved and loaded.
  for (int i = 0; i < 3; ++i) map.addCellReading({0, 0}, kMaxHapticForce_N, 1e300 * i);
  std::stringstream s;
  map.save(s);
  const HapticMap loaded = HapticMap::load(s);
  ASSERT_NE(loaded.find({0, 0}), nullptr);
  EXPECT_EQ(loaded.find({0, 0})->measurements, 3u);
}

// Found by test/fuzz/bumper_reading.cpp (corpus crash_far_pose.bin): a bumper pose 1e30 m away
// (an odometry glitch) was cast to an int cell index, undefined behaviour.
TEST(HapticMap, ReadingsBeyondTheRepresentableCellsAreRefused) {
  HapticMap map;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(1e30, 0.0, 0.0);
  try {
    map.addReading(T, 1.0, 0.0);
    FAIL() << "a reading 1e30 m away passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the representable cells"), std::string::npos)
        << e.what();
  }
  // The last representable cells, 2^20 - 1 cells (52428.75 m at 5 cm) from the origin, are fine.
  T.translation() = Eigen::Vector3d(-52428.7, 52428.0, 0.0);
  const std::size_t accepted = map.addReading(T, 1.0, 0.0);
  EXPECT_GT(accepted, 0u);
  T.translation().x() = -52428.85;  // cell -2^20 - 1
  EXPECT_THROW(map.addReading(T, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(map.addCellReading({HapticMap::kIndexLimit, 0}, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(map.addCellReading({0, std::numeric_limits<int>::min()}, 1.0, 0.0),
               std::invalid_argument);
  EXPECT_EQ(map.size(), accepted);  // only the accepted reading's cells
}

TEST(HapticMap, LoadFileRefusesTrailingContentAndNamesThePath) {
  const std::string path = ::testing::TempDir() + "haptic_map_test_load_file.txt";
  auto write = [&](const std::string& text) { std::ofstream(path, std::ios::trunc) << text; };
  auto error = [&]() {
    try {
      HapticMap::loadFile(path);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string two = "haptic_map 1 0.05 2\n1 2 3.0 0.01 1 0.0\n1 3 3.0 0.01 1 0.0\n";
  write(two + "\n  \n");
  EXPECT_EQ(error(), "no error");
  EXPECT_EQ(HapticMap::loadFile(path).size(), 2u);
  write(two + "1 4 3.0 0.01 1 0.0\n");  // a count one short: the third cell is junk
  EXPECT_EQ(error(), path + ": line 4: unexpected content after the 2 cells: '1 4 3.0 0.01 1 0.0'");
  write("haptic_map 1 0.05 -2\n");
  EXPECT_EQ(error(), path +
                         ": HapticMap::load: line 1: the cell count '-2' is not a non-negative "
                         "integer");
  write("");
  EXPECT_EQ(error(), path + ": is empty");
  std::remove(path.c_str());
  EXPECT_EQ(error(), path + ": cannot open");
  try {
    HapticMap::loadFile(::testing::TempDir());
    FAIL() << "a directory loaded";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(HapticMap, LoadRefusesNegativeCountsDuplicatesJunkAndOutOfRangeValues) {
  auto error = [](const std::string& text) {
    std::stringstream s(text);
    try {
      HapticMap::load(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string cell = "1 2 3.0 0.01 1 0.0\n";
  EXPECT_EQ(error("haptic_map 1 0.05 1\n" + cell), "no error");
  EXPECT_NE(error("haptic_map 1 0.05 -1\n" + cell).find("line 1: the cell count '-1'"),
            std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1 extra\n" + cell).find("line 1"), std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 2\n" + cell + cell).find("line 3: cell (1, 2) appears twice"),
            std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1\n1 2 3.0 0.01 1 0.0 junk\n").find("line 2: expected"),
            std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1\n1 2 3.0 0.01 -1 0.0\n").find("measurements '-1'"),
            std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1\n1 2 3.0 0.01 4294967296 0.0\n").find("measurements"),
            std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1\n1 2 -3.0 0.01 1 0.0\n").find("line 2: force_N"),
            std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1\n1 2 1e308 0.01 1 0.0\n").find("line 2: force_N"),
            std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1\n1 2 3.0 1e309 1 0.0\n").find("line 2"), std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 3\n" + cell).find("line 3: missing"), std::string::npos);
  EXPECT_NE(error("haptic_map 1 0.05 1\n1048576 2 3.0 0.01 1 0.0\n")
                .find("line 2: cell (1048576, 2) is outside the representable cells"),
            std::string::npos);
}

TEST(HapticMap, SaveLoadRoundTripsExactly) {
  HapticMap map;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-2.0, 2.0), f(0.0, 14.0);
  for (int i = 0; i < 50; ++i) map.addReading(pose(u(rng), u(rng), u(rng)), f(rng), 0.1 * i);
  std::stringstream s;
  map.save(s);
  const HapticMap loaded = HapticMap::load(s);
  ASSERT_EQ(loaded.size(), map.size());
  map.forEachCell([&](CellIndex c, const HapticCell& cell) {
    const HapticCell* other = loaded.find(c);
    ASSERT_NE(other, nullptr);
    EXPECT_EQ(other->force_N, cell.force_N);
    EXPECT_EQ(other->variance, cell.variance);
    EXPECT_EQ(other->measurements, cell.measurements);
    EXPECT_EQ(other->last_stamp_s, cell.last_stamp_s);
  });
  std::stringstream broken("haptic_map 1 0.05 2\n1 2 3.0 0.01 1 0.0\n1 x\n");
  try {
    HapticMap::load(broken);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace haptic_exploration

namespace haptic_exploration {
namespace {
TEST(HapticMap, CellsListsEveryTouchedCellOnce) {
  HapticMap map;
  map.addCellReading({1, 2}, 1.0, 0.0);
  map.addCellReading({1, 2}, 1.0, 0.1);
  map.addCellReading({-3, 4}, 5.0, 0.2);
  auto cells = map.cells();
  std::sort(cells.begin(), cells.end());
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0], (CellIndex{1, 2}));
  EXPECT_EQ(cells[1], (CellIndex{-3, 4}));
}

TEST(HapticMap, RaisingFtravFlipsPHapticOfAFusedCell) {
  HapticMap map;
  map.addCellReading({1, 1}, 3.0, 0.0);
  EXPECT_EQ(map.traversable({1, 1}), std::optional<bool>(false));  // eq. (2): 3 N > 2 N
  map.setTraversableForce(3.0);
  EXPECT_EQ(map.traversable({1, 1}), std::optional<bool>(true));  // 3 N <= 3 N
  EXPECT_NEAR(map.find({1, 1})->force_N, 3.0, 1e-12);
  EXPECT_THROW(map.setTraversableForce(-0.5), std::invalid_argument);
  EXPECT_EQ(map.params().traversable_force_N, 3.0);
}

}  // namespace
}  // namespace haptic_exploration
