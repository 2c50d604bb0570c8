// GP benchmark, side by side with scikit-learn's GaussianProcessRegressor (driven by
// bench/gp_vs_sklearn.py, which runs this program and sklearn on the same data).
//
//   build/bench/gp_vs_sklearn --export_dir=DIR [--export_max_n=N]   writes the seeded data of
//       every configuration (n <= N) and this GP's predictions to DIR (raw little-endian float64,
//       row-major) and exits.
//   build/bench/gp_vs_sklearn [benchmark flags]  runs the timings:
//     BM_GpAdd            one GaussianProcess::add at n samples (O(n^2) Cholesky row)
//     BM_RefreshPosterior one new sample + the refreshed posterior of all m queries
//                         (IncrementalPosterior::addSample: O(n^2 + m n)); also at n = 1000,
//                         m = 2059 (the ForcePredictor case without ForcePredictor)
//     BM_FullPredict      a fresh batch predict of all m queries (O(m n^2)) on a fitted model:
//                         the same work as sklearn's predict(return_std=True)
//     BM_ForcePredictorNewHapticCell  the same through ForcePredictor with 100k obstacle cells
//                         that share ~2k distinct A^AB descriptors (the realistic map case), at
//                         n = 200 and n = 1000 GP samples (trained descriptors); the new cell's
//                         descriptor is not trained yet, so it is a new sample
//     BM_ForcePredictorCellJoinsSample  a new haptic cell whose descriptor is trained: it joins
//                         that GP sample (one more reading: GaussianProcess::setReadings)
//     BM_ForcePredictorHapticBurst    one haptic burst of 7 new cells (one bumper reading) through
//                         the batch addOrUpdateTraining, as TrainingSet::train feeds it
//     BM_ForcePredictorReadAllCells   reading all 100k cells' predictions afterwards
//
// Data: d = 2 mimics A^AB (uniform in [-5, 5]^2, l_exp = 1); d = 8 mimics A^hist (normalised
// histograms of 29 cells drawn from a random colour mix, l_exp = 0.4). Targets uniform in
// [0, 14] N. Kernel eq. (19), sigma_exp = 1, sigma_n^2 = 0.1 (Table 3).

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "haptic_exploration/learning/force_predictor.hpp"
#include "haptic_exploration/learning/gaussian_process.hpp"
#include "haptic_exploration/learning/incremental_posterior.hpp"

namespace he = haptic_exploration;

namespace {

struct Data {
  Eigen::MatrixXd X;   // (n + 1) x d: n initial samples, then the "new" one
  Eigen::VectorXd y;   // n + 1
  Eigen::MatrixXd Xq;  // m x d
  double lengthscale = 1.0;
};

Eigen::MatrixXd inputs(std::mt19937& rng, Eigen::Index rows, int d) {
  Eigen::MatrixXd M(rows, d);
  if (d == 2) {
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = u(rng);
    return M;
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (Eigen::Index r = 0; r < rows; ++r) {
    std::vector<double> mix(static_cast<std::size_t>(d));
    for (double& w : mix) w = std::pow(u(rng), 3.0);  // a few dominant colours
    std::discrete_distribution<int> colour(mix.begin(), mix.end());
    M.row(r).setZero();
    for (int c = 0; c < 29; ++c) M(r, colour(rng)) += 1.0 / 29.0;
  }
  return M;
}

Data makeData(int n, int d, int m) {
  std::mt19937 rng(42u + static_cast<unsigned>(n * 131 + d * 7 + m));
  Data data;
  data.X = inputs(rng, n + 1, d);
  std::uniform_real_distribution<double> f(0.0, 14.0);
  data.y.resize(n + 1);
  for (Eigen::Index i = 0; i <= n; ++i) data.y[i] = f(rng);
  data.Xq = inputs(rng, m, d);
  data.lengthscale = d == 2 ? 1.0 : 0.4;
  return data;
}

he::GaussianProcessParams params(const Data& data) {
  he::GaussianProcessParams p;
  p.lengthscale = data.lengthscale;
  return p;
}

// The most recent configuration's data and posterior, built once per configuration (building
// the n = 1000, m = 100k posterior takes seconds and 800 MB).
struct Cache {
  std::tuple<int, int, int> key{-1, -1, -1};
  Data data;
  std::unique_ptr<he::IncrementalPosterior> posterior;
};
Cache& cached(int n, int d, int m, bool with_posterior) {
  static Cache cache;
  if (cache.key != std::make_tuple(n, d, m)) {
    cache.posterior.reset();
    cache.data = makeData(n, d, m);
    cache.key = {n, d, m};
  }
  if (with_posterior && !cache.posterior) {
    cache.posterior = std::make_unique<he::IncrementalPosterior>(d, params(cache.data));
    cache.posterior->reserve(static_cast<std::size_t>(m), static_cast<std::size_t>(n + 1));
    for (int i = 0; i < n; ++i) {
      cache.posterior->addSample(cache.data.X.row(i).transpose(), cache.data.y[i]);
    }
    cache.posterior->setQueries(cache.data.Xq);
  }
  return cache;
}

void BM_GpAdd(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), d = static_cast<int>(state.range(1));
  const Data data = makeData(n, d, 1);
  he::GaussianProcess gp(d, params(data));
  gp.fit(data.X.topRows(n), data.y.head(n));
  const Eigen::VectorXd x = data.X.row(n).transpose();
  for (auto _ : state) {
    gp.add(x, data.y[n]);
    state.PauseTiming();
    gp.removeLast();
    state.ResumeTiming();
  }
}

void BM_RefreshPosterior(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), d = static_cast<int>(state.range(1)),
            m = static_cast<int>(state.range(2));
  Cache& c = cached(n, d, m, true);
  const Eigen::VectorXd x = c.data.X.row(n).transpose();
  for (auto _ : state) {
    c.posterior->addSample(x, c.data.y[n]);
    benchmark::DoNotOptimize(c.posterior->variance(0));
    state.PauseTiming();
    c.posterior->removeLastSample();
    state.ResumeTiming();
  }
}

void BM_FullPredict(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), d = static_cast<int>(state.range(1)),
            m = static_cast<int>(state.range(2));
  Cache& c = cached(n, d, m, false);
  he::GaussianProcess gp(d, params(c.data));
  gp.fit(c.data.X, c.data.y);
  Eigen::VectorXd mean, var;
  for (auto _ : state) {
    gp.predict(c.data.Xq, mean, var);
    benchmark::DoNotOptimize(var.data());
  }
}

constexpr int kNewCellIterations = 100;

// The explorer's predictor at scale: 100k obstacle cells whose colours are drawn from 3000
// A^AB values (2,059 distinct), n haptic cells trained on n distinct ones of them (n GP
// samples), room for `extra` more samples so that no timed iteration pays for the factor's
// doubling (which copies it once per doubling of n, i.e. once in 1000 samples at n = 1000, but
// would fall into the timed iterations at n = 1000 -> 1100 if the capacity were 1024).
struct PredictorScene {
  std::mt19937 rng{42};
  he::ForcePredictor predictor;
  std::vector<Eigen::VectorXd> palette;
  std::vector<Eigen::VectorXd> distinct;  // the palette's distinct values, shuffled
  std::size_t trained = 0;                // distinct[0, trained) are trained
  std::uniform_int_distribution<std::size_t> pick;
  std::uniform_real_distribution<double> force{0.0, 14.0};

  PredictorScene(int n, int extra) {
    std::uniform_int_distribution<int> ab(-30, 30);
    predictor.reserve(4000, static_cast<std::size_t>(n + extra + 1));
    std::map<std::pair<int, int>, bool> seen;
    for (int i = 0; i < 3000; ++i) {
      const int a = ab(rng), b = ab(rng);
      palette.push_back(Eigen::Vector2d(a / 11.0 * 2, b / 11.0 * 2));
      if (seen.emplace(std::make_pair(a, b), true).second) distinct.push_back(palette.back());
    }
    std::shuffle(distinct.begin(), distinct.end(), rng);
    pick = std::uniform_int_distribution<std::size_t>(0, palette.size() - 1);
    for (int i = 0; i < 100000; ++i) {
      predictor.setObstacle({i % 400, i / 400}, palette[pick(rng)]);
    }
    for (int i = 0; i < n; ++i) {
      predictor.addOrUpdateTraining({-1 - i, 0}, untrainedColour(), force(rng));
    }
  }
  // A colour no training cell has yet (a new GP sample).
  const Eigen::VectorXd& untrainedColour() {
    if (trained == distinct.size()) throw std::runtime_error("PredictorScene: palette used up");
    return distinct[trained++];
  }
  // A colour of a training cell (the new cell joins its sample).
  const Eigen::VectorXd& trainedColour() {
    return distinct[std::uniform_int_distribution<std::size_t>(0, trained - 1)(rng)];
  }
};

void BM_ForcePredictorNewHapticCell(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  PredictorScene scene(n, kNewCellIterations);
  he::ForcePredictor& predictor = scene.predictor;
  state.counters["distinct_descriptors"] = static_cast<double>(predictor.distinctDescriptorCount());
  state.counters["obstacle_cells"] = static_cast<double>(predictor.obstacleCount());
  int next = n;
  for (auto _ : state) {
    // one new haptic cell: the shared predictions of all 100k cells are refreshed
    predictor.addOrUpdateTraining({-1 - next, 0}, scene.untrainedColour(), scene.force(scene.rng));
    ++next;
    benchmark::DoNotOptimize(predictor.prediction({0, 0}));
  }
  state.counters["final_n"] = static_cast<double>(predictor.gp().size());
}

void BM_ForcePredictorCellJoinsSample(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  PredictorScene scene(n, 0);
  he::ForcePredictor& predictor = scene.predictor;
  int next = n;
  for (auto _ : state) {
    // one new haptic cell of a trained colour: one more reading of that sample
    predictor.addOrUpdateTraining({-1 - next, 0}, scene.trainedColour(), scene.force(scene.rng));
    ++next;
    benchmark::DoNotOptimize(predictor.prediction({0, 0}));
  }
  state.counters["final_n"] = static_cast<double>(predictor.gp().size());
  state.counters["training_cells"] = static_cast<double>(predictor.trainingSize());
}

// One bumper reading's cells at once, as TrainingSet::train hands a haptic burst to the
// predictor (HapticMap updates 7 cells under the bumper's front edge per reading at defaults).
constexpr int kBurstCells = 7;
constexpr int kBurstIterations = 15;

void BM_ForcePredictorHapticBurst(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  PredictorScene scene(n, kBurstCells * kBurstIterations);
  he::ForcePredictor& predictor = scene.predictor;
  int next = n;
  std::vector<he::ForcePredictor::TrainingUpdate> burst(kBurstCells);
  for (auto _ : state) {
    state.PauseTiming();
    for (auto& u : burst) u = {{-1 - next++, 0}, scene.untrainedColour(), scene.force(scene.rng)};
    state.ResumeTiming();
    // kBurstCells new haptic cells: one refresh of the shared predictions of all 100k cells
    predictor.addOrUpdateTraining(burst);
    benchmark::DoNotOptimize(predictor.prediction({0, 0}));
  }
  state.counters["cells_per_burst"] = kBurstCells;
  state.counters["final_n"] = static_cast<double>(predictor.gp().size());
}

void configs(benchmark::internal::Benchmark* b) {
  for (int n : {50, 200, 1000})
    for (int d : {2, 8})
      for (int m : {10000, 100000}) b->Args({n, d, m});
  b->ArgNames({"n", "d", "m"})->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_GpAdd)
    ->ArgsProduct({{50, 200, 1000}, {2, 8}})
    ->ArgNames({"n", "d"})
    ->Unit(benchmark::kMicrosecond);
// The last configuration is IncrementalPosterior alone at the ForcePredictor benchmark's scale
// (2,059 distinct descriptors, n = 1000): V (8.2 MB) and the factor (4 MB) fit in a 32 MB L3.
BENCHMARK(BM_RefreshPosterior)->Apply(configs)->Args({1000, 2, 2059});
BENCHMARK(BM_FullPredict)->Apply(configs);
// Fixed iterations: every iteration adds a sample, so n runs from 200 to 300 (1000 to 1100).
BENCHMARK(BM_ForcePredictorNewHapticCell)
    ->Arg(200)
    ->Arg(1000)
    ->ArgName("n")
    ->Iterations(kNewCellIterations)
    ->Unit(benchmark::kMillisecond);

// Fixed iterations: n stays (the cells join trained samples).
BENCHMARK(BM_ForcePredictorCellJoinsSample)
    ->Arg(200)
    ->Arg(1000)
    ->ArgName("n")
    ->Iterations(kNewCellIterations)
    ->Unit(benchmark::kMillisecond);

// Fixed iterations: n runs from 1000 to 1105 (200 to 305), as the one-cell benchmark's.
BENCHMARK(BM_ForcePredictorHapticBurst)
    ->Arg(200)
    ->Arg(1000)
    ->ArgName("n")
    ->Iterations(kBurstIterations)
    ->Unit(benchmark::kMillisecond);

// Reading every obstacle cell's prediction (what a planner or a publisher does after a change).
void BM_ForcePredictorReadAllCells(benchmark::State& state) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> ab(-30, 30);
  he::ForcePredictor predictor;
  std::vector<Eigen::VectorXd> palette;
  for (int i = 0; i < 3000; ++i) {
    palette.push_back(Eigen::Vector2d(ab(rng) / 11.0 * 2, ab(rng) / 11.0 * 2));
  }
  std::uniform_int_distribution<std::size_t> pick(0, palette.size() - 1);
  for (int i = 0; i < 100000; ++i) predictor.setObstacle({i % 400, i / 400}, palette[pick(rng)]);
  std::uniform_real_distribution<double> f(0.0, 14.0);
  for (int i = 0; i < 200; ++i) {
    predictor.addOrUpdateTraining({-1 - i, 0}, palette[pick(rng)], f(rng));
  }
  for (auto _ : state) {
    double sum = 0.0;
    predictor.forEachPrediction(
        [&](he::CellIndex, const he::ForcePrediction& p) { sum += p.entropy_nat; });
    benchmark::DoNotOptimize(sum);
  }
  state.counters["cells"] =
      static_cast<double>(predictor.obstacleCount() + predictor.trainingSize());
}
BENCHMARK(BM_ForcePredictorReadAllCells)->Unit(benchmark::kMillisecond);

void writeArray(const std::string& path, const double* data, std::size_t count) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data),
            static_cast<std::streamsize>(count * sizeof(double)));
  if (!out) throw std::runtime_error("cannot write " + path);
}
void writeMatrix(const std::string& path, const Eigen::MatrixXd& M) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R = M;
  writeArray(path, R.data(), static_cast<std::size_t>(R.size()));
}

int exportAll(const std::string& dir, int max_n) {
  std::ofstream manifest(dir + "/manifest.txt");
  for (int n : {50, 200, 1000}) {
    if (n > max_n) continue;
    for (int d : {2, 8}) {
      for (int m : {10000, 100000}) {
        const Data data = makeData(n, d, m);
        const std::string p = dir + "/n" + std::to_string(n) + "_d" + std::to_string(d) + "_m" +
                              std::to_string(m) + "_";
        writeMatrix(p + "X.f64", data.X);
        writeMatrix(p + "y.f64", data.y);
        writeMatrix(p + "Xq.f64", data.Xq);
        // Incremental path: n samples, queries, then the new sample as a rank-one refresh.
        he::IncrementalPosterior post(d, params(data));
        for (int i = 0; i < n; ++i) post.addSample(data.X.row(i).transpose(), data.y[i]);
        post.setQueries(data.Xq);
        post.addSample(data.X.row(n).transpose(), data.y[n]);
        Eigen::VectorXd mi(m), vi(m);
        for (int j = 0; j < m; ++j) {
          mi[j] = post.mean(static_cast<std::size_t>(j));
          vi[j] = post.variance(static_cast<std::size_t>(j));
        }
        Eigen::VectorXd mb, vb;
        post.gp().predict(data.Xq, mb, vb);
        writeMatrix(p + "mean_inc.f64", mi);
        writeMatrix(p + "var_inc.f64", vi);
        writeMatrix(p + "mean_batch.f64", mb);
        writeMatrix(p + "var_batch.f64", vb);
        manifest << n << ' ' << d << ' ' << m << ' ' << data.lengthscale << '\n';
        std::cout << "exported n=" << n << " d=" << d << " m=" << m
                  << " (incremental vs batch: max |dmean| " << (mi - mb).cwiseAbs().maxCoeff()
                  << ", max |dvar| " << (vi - vb).cwiseAbs().maxCoeff() << ")\n";
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int max_n = 1000;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--export_max_n=", 15) == 0) max_n = std::atoi(argv[i] + 15);
  }
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--export_dir=", 13) == 0) return exportAll(argv[i] + 13, max_n);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
