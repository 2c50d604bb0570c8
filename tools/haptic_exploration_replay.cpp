// haptic_exploration_replay --dataset F.csv --sequence "A,B,C" [--test-fraction 0.3] [--seed N]
//   [--descriptor ab|hist] [--lengthscale L] [--json OUT.json]
// The sequential-learning protocol of Sec. 5.3 / Table 5 (see learning/sequential_replay.hpp).
// Exits 2 on bad usage or a dataset it refuses (the message names the line and the column), 1
// when a file cannot be read or written.

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptic_exploration/learning/sequential_replay.hpp"

namespace {

constexpr const char* kUsage =
    "usage: haptic_exploration_replay --dataset F.csv --sequence \"A,B,C\" [--test-fraction 0.3]\n"
    "         [--seed N] [--descriptor ab|hist] [--lengthscale L] [--json OUT.json]\n"
    "  CSV: header 'terrain,force,f1,...,fd', one sample a row (force in N, f = descriptor).\n"
    "  --descriptor defaults to ab for d = 2 and hist otherwise; it sets l_exp (1 / 0.4,\n"
    "  Table 3) unless --lengthscale is given.\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double toNumber(const std::string& flag, const std::string& v) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty()) throw UsageError(flag + " expects a number, got '" + v + "'");
  return x;
}

std::vector<std::string> splitSequence(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b == std::string::npos) throw UsageError("--sequence has an empty terrain name");
    out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace haptic_exploration;
  std::string dataset_path, sequence, descriptor, json_path;
  ReplayOptions options;
  double lengthscale = 0.0;
  try {
    std::set<std::string> given;  // an option given twice: which value did the caller mean?
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (!given.insert(flag).second) throw UsageError("option " + flag + " given twice");
      if (i + 1 >= argc) throw UsageError(flag + " needs a value (or is unknown)");
      const std::string value = argv[++i];
      if (flag == "--dataset") {
        dataset_path = value;
      } else if (flag == "--sequence") {
        sequence = value;
      } else if (flag == "--test-fraction") {
        options.test_fraction = toNumber(flag, value);
      } else if (flag == "--seed") {
        const double s = toNumber(flag, value);
        if (s < 0 || s > 4294967295.0 || s != static_cast<double>(static_cast<std::uint32_t>(s))) {
          throw UsageError("--seed expects an integer in [0, 2^32), got '" + value + "'");
        }
        options.seed = static_cast<std::uint32_t>(s);
      } else if (flag == "--descriptor") {
        if (value != "ab" && value != "hist") {
          throw UsageError("--descriptor must be ab or hist, got '" + value + "'");
        }
        descriptor = value;
      } else if (flag == "--lengthscale") {
        lengthscale = toNumber(flag, value);
        if (!(lengthscale > 0.0)) throw UsageError("--lengthscale must be > 0");
      } else if (flag == "--json") {
        json_path = value;
      } else {
        throw UsageError("unknown option '" + flag + "'");
      }
    }
    if (dataset_path.empty()) throw UsageError("--dataset is required");
    if (sequence.empty()) throw UsageError("--sequence is required");
    options.sequence = splitSequence(sequence);
  } catch (const UsageError& e) {
    std::cerr << "haptic_exploration_replay: " << e.what() << "\n" << kUsage;
    return 2;
  }

  try {
    std::ifstream in(dataset_path);
    if (!in) throw std::invalid_argument(dataset_path + ": cannot open");
    const TerrainDataset data = parseTerrainCsv(in, dataset_path);
    if (descriptor.empty()) descriptor = data.feature_dim == 2 ? "ab" : "hist";
    const int expected_dim = descriptor == "ab" ? 2 : 8;
    if (data.feature_dim != expected_dim) {
      throw std::invalid_argument(dataset_path + ":1: --descriptor " + descriptor + " needs " +
                                  std::to_string(expected_dim) +
                                  " feature columns, the header has " +
                                  std::to_string(data.feature_dim));
    }
    options.gp.lengthscale = lengthscale > 0.0 ? lengthscale : (descriptor == "ab" ? 1.0 : 0.4);
    const ReplayResult result = runSequentialReplay(data, options);
    std::cout << "dataset " << dataset_path << ": " << data.samples.size() << " rows, "
              << data.terrains.size() << " terrains, d = " << data.feature_dim << ", descriptor "
              << descriptor << ", l_exp = " << options.gp.lengthscale << ", test fraction "
              << options.test_fraction << ", seed " << options.seed << "\n\n"
              << formatReplayTable(result);
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      out << replayResultToJson(result);
      if (!out) throw std::runtime_error(json_path + ": cannot write");
      std::cout << "wrote " << json_path << "\n";
    }
  } catch (const std::invalid_argument& e) {
    // A dataset or option the protocol cannot take (line and column named): bad input.
    std::cerr << "haptic_exploration_replay: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "haptic_exploration_replay: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
