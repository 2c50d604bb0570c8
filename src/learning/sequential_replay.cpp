#include "haptic_exploration/learning/sequential_replay.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace haptic_exploration {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parseDouble(const std::string& text, double& value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno == 0;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The bounds parseTerrainCsv applies, for a dataset built in code.
void checkSample(const TerrainSample& s, std::size_t index) {
  const std::string where = "runSequentialReplay: sample " + std::to_string(index) +
                            (s.line > 0 ? " (line " + std::to_string(s.line) + ")" : "");
  if (!(std::abs(s.force_N) <= kMaxDatasetForce_N)) {
    throw std::invalid_argument(where + ": force " + number(s.force_N) +
                                " N is not finite or beyond +-" + number(kMaxDatasetForce_N) +
                                " N (kMaxDatasetForce_N)");
  }
  for (Eigen::Index k = 0; k < s.features.size(); ++k) {
    if (!(std::abs(s.features[k]) <= kMaxDatasetFeature)) {
      throw std::invalid_argument(where + ": feature " + std::to_string(k + 1) + " = " +
                                  number(s.features[k]) + " is not finite or beyond +-" +
                                  number(kMaxDatasetFeature) + " (kMaxDatasetFeature)");
    }
  }
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

TerrainDataset parseTerrainCsv(std::istream& in, const std::string& source) {
  auto fail = [&](std::size_t line, const std::string& what) {
    throw std::invalid_argument(source + ":" + std::to_string(line) + ": " + what);
  };
  TerrainDataset data;
  std::unordered_map<std::string, std::size_t> seen;
  std::string raw;
  std::size_t line_no = 0;
  std::size_t columns = 0;
  std::vector<std::string> header;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    std::vector<std::string> cells = splitCsv(line);
    for (auto& c : cells) c = trim(c);
    if (header.empty()) {
      header = cells;
      if (header.size() < 3 || header[0] != "terrain" || header[1] != "force") {
        fail(line_no, "expected a header 'terrain,force,f1,...,fd' (d >= 1), got '" + line + "'");
      }
      columns = header.size();
      data.feature_dim = static_cast<int>(columns - 2);
      continue;
    }
    if (cells.size() != columns) {
      fail(line_no,
           "expected " + std::to_string(columns) + " columns, got " + std::to_string(cells.size()));
    }
    if (cells[0].empty()) fail(line_no, "empty terrain name");
    TerrainSample s;
    s.terrain = cells[0];
    s.line = line_no;
    s.features.resize(data.feature_dim);
    for (std::size_t c = 1; c < columns; ++c) {
      double v = 0.0;
      const std::string column = "column '" + header[c] + "' (" + std::to_string(c + 1) + ")";
      if (!parseDouble(cells[c], v) || !std::isfinite(v)) {
        fail(line_no, column + " is not a finite number: '" + cells[c] + "'");
      }
      const double bound = c == 1 ? kMaxDatasetForce_N : kMaxDatasetFeature;
      if (!(std::abs(v) <= bound)) {
        fail(line_no, column + ": " + cells[c] + " is beyond the bound of +-" + number(bound) +
                          (c == 1 ? " N (kMaxDatasetForce_N)" : " (kMaxDatasetFeature)"));
      }
      if (c == 1) {
        s.force_N = v;
      } else {
        s.features[static_cast<Eigen::Index>(c - 2)] = v;
      }
    }
    if (seen.emplace(s.terrain, data.terrains.size()).second) data.terrains.push_back(s.terrain);
    data.samples.push_back(std::move(s));
  }
  if (header.empty()) {
    fail(std::max<std::size_t>(line_no, 1),
         "empty file, expected a header 'terrain,force,f1,...,fd'");
  }
  if (data.samples.empty()) fail(line_no, "no data rows after the header");
  return data;
}

ReplayResult runSequentialReplay(const TerrainDataset& dataset, const ReplayOptions& options) {
  if (!(options.test_fraction > 0.0 && options.test_fraction < 1.0)) {
    throw std::invalid_argument("runSequentialReplay: test_fraction must be in (0, 1), got " +
                                std::to_string(options.test_fraction));
  }
  if (options.sequence.empty()) {
    throw std::invalid_argument("runSequentialReplay: the sequence is empty");
  }
  for (std::size_t i = 0; i < dataset.samples.size(); ++i) {
    if (dataset.samples[i].features.size() != dataset.feature_dim) {
      throw std::invalid_argument("runSequentialReplay: sample " + std::to_string(i) + " has " +
                                  std::to_string(dataset.samples[i].features.size()) +
                                  " features, the dataset " + std::to_string(dataset.feature_dim));
    }
    checkSample(dataset.samples[i], i);
  }
  const std::size_t T = dataset.terrains.size();
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t t = 0; t < T; ++t) index[dataset.terrains[t]] = t;
  std::vector<std::size_t> order;
  for (const std::string& name : options.sequence) {
    const auto it = index.find(name);
    if (it == index.end()) {
      std::string known;
      for (const auto& n : dataset.terrains) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument("runSequentialReplay: unknown terrain '" + name +
                                  "' in the sequence (the dataset has: " + known + ")");
    }
    if (std::find(order.begin(), order.end(), it->second) != order.end()) {
      throw std::invalid_argument("runSequentialReplay: terrain '" + name +
                                  "' appears twice in the sequence");
    }
    order.push_back(it->second);
  }
  // Seeded split per terrain, in dataset order so the split does not depend on the sequence.
  std::vector<std::vector<std::size_t>> train(T), test(T);
  {
    std::vector<std::vector<std::size_t>> rows(T);
    for (std::size_t i = 0; i < dataset.samples.size(); ++i) {
      rows[index.at(dataset.samples[i].terrain)].push_back(i);
    }
    std::mt19937 rng(options.seed);
    for (std::size_t t = 0; t < T; ++t) {
      if (rows[t].size() < 2) {
        throw std::invalid_argument("runSequentialReplay: terrain '" + dataset.terrains[t] +
                                    "' has " + std::to_string(rows[t].size()) +
                                    " rows; a train/test split needs >= 2");
      }
      std::shuffle(rows[t].begin(), rows[t].end(), rng);
      const auto n = rows[t].size();
      const auto n_test = std::clamp<std::size_t>(
          static_cast<std::size_t>(std::lround(options.test_fraction * static_cast<double>(n))), 1,
          n - 1);
      test[t].assign(rows[t].begin(), rows[t].begin() + static_cast<std::ptrdiff_t>(n_test));
      train[t].assign(rows[t].begin() + static_cast<std::ptrdiff_t>(n_test), rows[t].end());
    }
  }
  ReplayResult result;
  result.sequence = options.sequence;
  result.terrains = dataset.terrains;
  for (std::size_t t = 0; t < T; ++t) {
    double mean = 0.0;
    for (const std::size_t i : test[t]) mean += dataset.samples[i].force_N;
    mean /= static_cast<double>(test[t].size());
    double var = 0.0;
    for (const std::size_t i : test[t]) var += std::pow(dataset.samples[i].force_N - mean, 2);
    result.ground_truth_mean_N.push_back(mean);
    result.ground_truth_stddev_N.push_back(std::sqrt(var / static_cast<double>(test[t].size())));
    result.train_size.push_back(train[t].size());
    result.test_size.push_back(test[t].size());
  }
  GaussianProcess gp(dataset.feature_dim, options.gp);
  for (const std::size_t learned : order) {
    for (const std::size_t i : train[learned]) {
      gp.add(dataset.samples[i].features, dataset.samples[i].force_N);
    }
    ReplayStep step;
    step.learned = dataset.terrains[learned];
    for (std::size_t t = 0; t < T; ++t) {
      const auto m = static_cast<Eigen::Index>(test[t].size());
      Eigen::MatrixXd Xq(m, dataset.feature_dim);
      Eigen::VectorXd f(m);
      for (Eigen::Index j = 0; j < m; ++j) {
        const TerrainSample& s = dataset.samples[test[t][static_cast<std::size_t>(j)]];
        Xq.row(j) = s.features.transpose();
        f[j] = s.force_N;
      }
      Eigen::VectorXd mu, var;
      gp.predict(Xq, mu, var);
      TerrainScore score;
      score.terrain = dataset.terrains[t];
      score.prediction_N = mu.mean();
      double entropy = 0.0;
      for (Eigen::Index j = 0; j < m; ++j) entropy += Prediction{mu[j], var[j]}.entropy();
      score.entropy_nat = entropy / static_cast<double>(m);
      score.rmse_N = std::sqrt((mu - f).squaredNorm() / static_cast<double>(m));
      // Within the bounds above nothing overflows; a non-finite score is still never "known".
      score.known = std::isfinite(score.prediction_N) && std::isfinite(score.rmse_N) &&
                    score.entropy_nat < options.entropy_threshold_nat;
      step.terrains.push_back(score);
    }
    result.steps.push_back(std::move(step));
  }
  return result;
}

std::string replayResultToJson(const ReplayResult& r) {
  std::ostringstream o;
  o << "{\n  \"sequence\": [";
  for (std::size_t i = 0; i < r.sequence.size(); ++i) {
    o << (i ? ", " : "") << jsonString(r.sequence[i]);
  }
  o << "],\n  \"ground_truth\": {";
  for (std::size_t t = 0; t < r.terrains.size(); ++t) {
    o << (t ? ", " : "") << jsonString(r.terrains[t])
      << ": {\"mean\": " << jsonNumber(r.ground_truth_mean_N[t])
      << ", \"stddev\": " << jsonNumber(r.ground_truth_stddev_N[t])
      << ", \"train\": " << r.train_size[t] << ", \"test\": " << r.test_size[t] << "}";
  }
  o << "},\n  \"steps\": [";
  for (std::size_t s = 0; s < r.steps.size(); ++s) {
    const ReplayStep& step = r.steps[s];
    o << (s ? "," : "") << "\n    {\"learned\": " << jsonString(step.learned)
      << ", \"terrains\": {";
    for (std::size_t t = 0; t < step.terrains.size(); ++t) {
      const TerrainScore& x = step.terrains[t];
      o << (t ? ", " : "") << "\n      " << jsonString(x.terrain)
        << ": {\"prediction\": " << jsonNumber(x.prediction_N)
        << ", \"entropy\": " << jsonNumber(x.entropy_nat) << ", \"rmse\": " << jsonNumber(x.rmse_N)
        << ", \"known\": " << (x.known ? "true" : "false") << "}";
    }
    o << "}}";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

std::string formatReplayTable(const ReplayResult& r) {
  std::ostringstream o;
  char buf[64];
  const int col = 27;
  auto pad = [](std::string s, std::size_t w) {
    if (s.size() < w) s.append(w - s.size(), ' ');
    return s;
  };
  o << pad("", 16);
  for (const auto& t : r.terrains) o << pad(t, col);
  o << "\n" << pad("Ground truth", 16);
  for (std::size_t t = 0; t < r.terrains.size(); ++t) {
    std::snprintf(buf, sizeof buf, "%.3f +- %.3f", r.ground_truth_mean_N[t],
                  r.ground_truth_stddev_N[t]);
    o << pad(buf, col);
  }
  o << "\n" << pad("Learning step", 16);
  for (std::size_t t = 0; t < r.terrains.size(); ++t) o << pad("Pred.  Entropy  RMSE", col);
  o << "\n";
  for (const ReplayStep& step : r.steps) {
    o << pad(step.learned, 16);
    for (const TerrainScore& x : step.terrains) {
      std::snprintf(buf, sizeof buf, "%6.3f %7.3f%s %6.3f", x.prediction_N, x.entropy_nat,
                    x.known ? "*" : " ", x.rmse_N);
      o << pad(buf, col);
    }
    o << "\n";
  }
  o << "(* = known: mean test entropy below I_thr)\n";
  return o.str();
}

}  // namespace haptic_exploration
