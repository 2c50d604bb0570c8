#pragma once
// The sequential-learning protocol of the outdoor experiment (paper Sec. 5.3, Table 5) on a
// dataset of (terrain, force, descriptor) rows: per terrain a seeded random train/test split;
// the terrains' training sets are presented to one GP in the given sequence; after each step
// every terrain's test set is scored (mean prediction, mean entropy eq. (13), RMSE, and
// "known" = mean entropy < I_thr). Used by tools/haptic_exploration_replay.cpp.

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "haptic_exploration/learning/gaussian_process.hpp"

namespace haptic_exploration {

struct TerrainSample {
  std::string terrain;
  double force_N = 0.0;
  Eigen::VectorXd features;  ///< the appearance descriptor (A^AB or A^hist) as the GP sees it
  std::size_t line = 0;      ///< 1-based line in the CSV
};

struct TerrainDataset {
  std::vector<std::string> terrains;  ///< in order of first appearance
  std::vector<TerrainSample> samples;
  int feature_dim = 0;
};

/// Largest |force| a dataset row may state [N]. The bumper's servo reads tens of newtons at most
/// (Table 5's rigid obstacles: 14 N); a force far beyond is a corrupt value, and one near the
/// double range (1e308) would overflow the GP's mean of the targets to Inf and its predictions
/// to NaN.
constexpr double kMaxDatasetForce_N = 1e4;
/// Largest |feature| a dataset row may state. The descriptors are Lab a, b (within +-128) or
/// histogram fractions (within [0, 1]); the bound keeps squared distances between descriptors
/// (d * (2 bound)^2) far from overflow.
constexpr double kMaxDatasetFeature = 1e6;

/// Parses `terrain,force,f1,...,fd` with a header row whose first two columns are `terrain` and
/// `force` (d >= 1 feature columns, any names). Blank lines are skipped, CRLF accepted.
/// @throw std::invalid_argument "<source>:<line>: <what>" on an empty file, a bad header, a row
///        with the wrong number of columns, an empty terrain name, a non-number or non-finite
///        value, a force beyond kMaxDatasetForce_N or a feature beyond kMaxDatasetFeature (the
///        message names the column by number and header name), or no data rows.
TerrainDataset parseTerrainCsv(std::istream& in, const std::string& source = "dataset");

struct ReplayOptions {
  std::vector<std::string> sequence;    ///< terrains in learning order (each once)
  double test_fraction = 0.3;           ///< per terrain, in (0, 1); >= 1 test and 1 train row
  std::uint32_t seed = 42;              ///< std::mt19937 seed of the splits
  GaussianProcessParams gp{};           ///< Table 3 (set lengthscale per descriptor)
  double entropy_threshold_nat = 0.26;  ///< I_thr (Table 3)
};

struct TerrainScore {
  std::string terrain;
  double prediction_N = 0.0;  ///< test-set mean of mu_F
  double entropy_nat = 0.0;   ///< test-set mean of eq. (13)
  double rmse_N = 0.0;        ///< RMSE of mu_F against the measured forces
  bool known = false;         ///< entropy_nat < I_thr (never for a non-finite prediction)
};

struct ReplayStep {
  std::string learned;                 ///< the terrain presented in this step
  std::vector<TerrainScore> terrains;  ///< every terrain, in dataset order
};

struct ReplayResult {
  std::vector<std::string> sequence;
  std::vector<std::string> terrains;        ///< dataset order
  std::vector<double> ground_truth_mean_N;  ///< per terrain, over its test set
  std::vector<double> ground_truth_stddev_N;
  std::vector<std::size_t> train_size, test_size;
  std::vector<ReplayStep> steps;
};

/// Runs the protocol. @throw std::invalid_argument naming an unknown or repeated terrain in the
/// sequence, an empty sequence, a bad test_fraction, or a terrain with fewer than 2 rows.
ReplayResult runSequentialReplay(const TerrainDataset& dataset, const ReplayOptions& options);

/// {"sequence": [...], "steps": [{"learned": NAME, "terrains": {NAME: {"prediction": x,
///  "entropy": x, "rmse": x, "known": bool}}}]} plus "ground_truth" (mean, stddev per terrain).
std::string replayResultToJson(const ReplayResult& result);

/// A plain-text table shaped like Table 5 (known entries marked with '*').
std::string formatReplayTable(const ReplayResult& result);

}  // namespace haptic_exploration
