#include "haptic_exploration/learning/sequential_replay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace haptic_exploration {
namespace {

TerrainDataset shippedDataset() {
  const std::string path =
      std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/data/outdoor_terrains_synthetic.csv";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return parseTerrainCsv(in, path);
}

std::string parseError(const std::string& csv) {
  std::istringstream in(csv);
  try {
    parseTerrainCsv(in, "t.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(SequentialReplay, ShippedDatasetHasFourTerrainsNearTable5) {
  const TerrainDataset d = shippedDataset();
  ASSERT_EQ(d.terrains.size(), 4u);
  EXPECT_EQ(d.feature_dim, 8);
  EXPECT_EQ(d.samples.size(), 240u);
  for (const TerrainSample& s : d.samples) EXPECT_NEAR(s.features.sum(), 1.0, 1e-5);  // A^hist
}

class ReplaySequence : public ::testing::TestWithParam<std::vector<std::string>> {};

TEST_P(ReplaySequence, LearnedTerrainsBecomeKnownAndUnlearnedOnesDoNot) {
  const TerrainDataset d = shippedDataset();
  ReplayOptions options;
  options.sequence = GetParam();
  options.gp.lengthscale = 0.4;  // Table 3, histogram features
  const ReplayResult r = runSequentialReplay(d, options);
  ASSERT_EQ(r.steps.size(), 4u);
  std::vector<std::string> learned;
  for (const ReplayStep& step : r.steps) {
    learned.push_back(step.learned);
    ASSERT_EQ(step.terrains.size(), 4u);
    for (const TerrainScore& s : step.terrains) {
      const bool was_learned =
          std::find(learned.begin(), learned.end(), s.terrain) != learned.end();
      EXPECT_EQ(s.known, was_learned)
          << "after " << step.learned << ": " << s.terrain << " entropy " << s.entropy_nat;
      if (was_learned) {
        EXPECT_LT(s.rmse_N, 1.0) << s.terrain;
      } else {
        EXPECT_GT(s.entropy_nat, 1.0) << s.terrain;  // near the prior's 1.419 nat
      }
    }
  }
  // Learning the first terrain only: every other terrain is predicted at the training mean.
  const ReplayStep& first = r.steps.front();
  for (const TerrainScore& s : first.terrains) {
    EXPECT_NEAR(s.prediction_N, first.terrains[0].prediction_N, 3.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table5Sequences, ReplaySequence,
    ::testing::Values(std::vector<std::string>{"sparse_grass", "dense_grass", "tree_trunk", "rock"},
                      std::vector<std::string>{"dense_grass", "rock", "sparse_grass", "tree_trunk"},
                      std::vector<std::string>{"tree_trunk", "rock", "sparse_grass",
                                               "dense_grass"}));

TEST(SequentialReplay, SameSeedSameResultAndJsonShape) {
  const TerrainDataset d = shippedDataset();
  ReplayOptions options;
  options.sequence = {"rock", "sparse_grass"};
  options.gp.lengthscale = 0.4;
  const std::string a = replayResultToJson(runSequentialReplay(d, options));
  EXPECT_EQ(a, replayResultToJson(runSequentialReplay(d, options)));
  EXPECT_NE(a.find("\"sequence\": [\"rock\", \"sparse_grass\"]"), std::string::npos);
  EXPECT_NE(a.find("\"learned\": \"sparse_grass\""), std::string::npos);
  EXPECT_NE(a.find("\"known\": true"), std::string::npos);
  EXPECT_NE(a.find("\"rmse\": "), std::string::npos);
  options.seed = 7;
  EXPECT_NE(a, replayResultToJson(runSequentialReplay(d, options)));
}

TEST(SequentialReplay, BadSequencesAreRejectedByName) {
  const TerrainDataset d = shippedDataset();
  ReplayOptions options;
  options.sequence = {"rock", "lava"};
  try {
    runSequentialReplay(d, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'lava'"), std::string::npos);
  }
  options.sequence = {"rock", "rock"};
  EXPECT_THROW(runSequentialReplay(d, options), std::invalid_argument);
  options.sequence = {};
  EXPECT_THROW(runSequentialReplay(d, options), std::invalid_argument);
  options.sequence = {"rock"};
  options.test_fraction = 1.0;
  EXPECT_THROW(runSequentialReplay(d, options), std::invalid_argument);
}

TEST(SequentialReplay, AbsurdForcesAndFeaturesAreRefusedNamingLineAndColumn) {
  // 1e308 is a finite double: two of them overflow the GP's prior mean to Inf.
  const std::string force = parseError("terrain,force,f1\na,1,0.5\na,1e308,0.5\n");
  EXPECT_NE(force.find("t.csv:3: column 'force' (2)"), std::string::npos) << force;
  EXPECT_NE(force.find("kMaxDatasetForce_N"), std::string::npos) << force;
  const std::string feature = parseError("terrain,force,a,b\na,1,0.5,-2e300\n");
  EXPECT_NE(feature.find("t.csv:2: column 'b' (4)"), std::string::npos) << feature;
  EXPECT_NE(feature.find("kMaxDatasetFeature"), std::string::npos) << feature;
  EXPECT_NE(parseError("terrain,force,f1\na,inf,0.5\n").find("t.csv:2: column 'force'"),
            std::string::npos);
  EXPECT_NE(parseError("terrain,force,f1\na,1e309,0.5\n").find("not a finite number"),
            std::string::npos);
  // At the bounds: accepted.
  EXPECT_EQ(parseError("terrain,force,f1\na,1e4,-1e6\n"), "no error");
}

TEST(SequentialReplay, ADatasetBuiltInCodeMeetsTheSameBoundsAndNoNaNIsKnown) {
  std::istringstream in(
      "terrain,force,f1\na,1,0.1\na,1.1,0.12\na,0.9,0.11\nb,5,0.9\nb,5.2,0.92\n"
      "b,4.9,0.91\n");
  TerrainDataset data = parseTerrainCsv(in, "t.csv");
  ReplayOptions options;
  options.sequence = {"a", "b"};
  options.test_fraction = 0.34;
  const ReplayResult fine = runSequentialReplay(data, options);
  for (const ReplayStep& step : fine.steps) {
    for (const TerrainScore& t : step.terrains) EXPECT_TRUE(std::isfinite(t.prediction_N));
  }
  data.samples[1].force_N = 1e308;
  try {
    runSequentialReplay(data, options);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  data.samples[1].force_N = 1.1;
  data.samples[4].features[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(runSequentialReplay(data, options), std::invalid_argument);
}

TEST(SequentialReplay, BadCsvErrorsNameTheLine) {
  EXPECT_NE(parseError("").find("t.csv:1: empty file"), std::string::npos);
  EXPECT_NE(parseError("name,force,f1\n").find("t.csv:1: expected a header"), std::string::npos);
  EXPECT_NE(parseError("terrain,force,f1\n").find("no data rows"), std::string::npos);
  EXPECT_NE(parseError("terrain,force,f1,f2\na,1,0.5,0.5\nb,2,0.5\n")
                .find("t.csv:3: expected 4 columns, got 3"),
            std::string::npos);
  EXPECT_NE(parseError("terrain,force,f1\na,1,0.5\n\nb,x1,0.5\n").find("t.csv:4: column 'force'"),
            std::string::npos);
  EXPECT_NE(parseError("terrain,force,f1\na,1,nan\n").find("t.csv:2: column 'f1'"),
            std::string::npos);
  EXPECT_NE(parseError("terrain,force,f1\n,1,0.5\n").find("t.csv:2: empty terrain"),
            std::string::npos);
  std::istringstream crlf("terrain,force,f1\r\na,1.5,0.25\r\n");
  const TerrainDataset d = parseTerrainCsv(crlf);
  ASSERT_EQ(d.samples.size(), 1u);
  EXPECT_EQ(d.samples[0].force_N, 1.5);
  EXPECT_EQ(d.samples[0].features[0], 0.25);
  EXPECT_EQ(d.samples[0].line, 2u);
}

}  // namespace
}  // namespace haptic_exploration
