// A* on a 1000 x 1000 grid (~20 % random obstacles, penalty c_d from the obstacle distance),
// corner to corner; anchor: Boost Graph Library's astar_search on the same graph, costs and
// heuristic (planPath's: the plain octile distance), its property maps allocated once outside
// the timing as planPath's workspace is, measured in the same run. Both report the path cost; the
// program fails the benchmark if they differ. Two penalty fields on the same obstacles: a mild
// linear one (0.05 at an obstacle, 0 beyond 0.25 m) and the c_d the robot plans with
// (computeObstacleDistance, default ObstacleDistanceParams: (1 - d / 0.6 m)^2).
// BM_AStar_OursInSharedLibrary runs the same query with planPath instantiated in a shared library
// (bench/astar_bench_plugin.hpp), as a nodelet that plans would.
//
//   taskset -c 1 ./build/bench/astar_bench --benchmark_repetitions=5
//       --benchmark_enable_random_interleaving=true    (one line)
// Interleaved repetitions let ours and BGL sample the same phases of a machine whose speed
// varies over seconds (docs/performance.md, "This machine's two speeds").

#include <benchmark/benchmark.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/astar_search.hpp>
#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "astar_bench_plugin.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/map/obstacle_distance.hpp"
#include "haptic_exploration/planning/astar.hpp"
#include "haptic_exploration/planning/dijkstra.hpp"

namespace {

using haptic_exploration::CellIndex;
using haptic_exploration::GridLayer;

constexpr int kSide = 1000;
constexpr double kResolution = 0.05;      // d_nu [m], Table 3
constexpr double kPenaltyRange_m = 0.25;  // c_d falls to 0 at this obstacle distance
constexpr double kPenaltyMax = 0.05;      // c_d next to an obstacle [cost units]

struct World {
  GridLayer<std::uint8_t> free;
  GridLayer<float> penalty;
  CellIndex start{0, 0};
  CellIndex goal{kSide - 1, kSide - 1};
};

enum class Penalty { kMild, kRobot };

const World& world(Penalty kind = Penalty::kMild) {
  static const World mild = [] {
    World out{GridLayer<std::uint8_t>({0, 0}, kSide, kSide, 1),
              GridLayer<float>({0, 0}, kSide, kSide, 0.f)};
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (auto& v : out.free.data()) v = u(rng) < 0.2 ? 0 : 1;
    for (int dy = 0; dy < 3; ++dy) {
      for (int dx = 0; dx < 3; ++dx) {
        out.free[CellIndex{dx, dy}] = 1;
        out.free[CellIndex{kSide - 1 - dx, kSide - 1 - dy}] = 1;
      }
    }
    // Obstacle distance (exact Euclidean distance transform) -> linearly decreasing c_d.
    cv::Mat free_mask(kSide, kSide, CV_8U, out.free.data().data());
    cv::Mat distance;
    cv::distanceTransform(free_mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) {
        const double d_m = distance.at<float>(y, x) * kResolution;
        out.penalty[CellIndex{x, y}] =
            static_cast<float>(kPenaltyMax * std::max(0.0, 1.0 - d_m / kPenaltyRange_m));
      }
    }
    return out;
  }();
  static const World robot = [] {
    World out = mild;
    GridLayer<std::int8_t> geometric(out.free.origin(), kSide, kSide, 1);
    for (std::size_t i = 0; i < geometric.size(); ++i) {
      geometric.data()[i] = out.free.data()[i] != 0 ? 1 : 0;
    }
    out.penalty = haptic_exploration::computeObstacleDistance(geometric, kResolution, {}).penalty;
    return out;
  }();
  return kind == Penalty::kMild ? mild : robot;
}

// ---- Boost Graph Library anchor
// ------------------------------------------------------------------
using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, double>>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;

// Built in place (a copied adjacency_list trips GCC's -Wmaybe-uninitialized inside Boost).
std::unique_ptr<Graph> buildBoostGraph(const World& w) {
  {
    auto owned = std::make_unique<Graph>(static_cast<std::size_t>(kSide) * kSide);
    Graph& graph = *owned;
    const auto isFree = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < kSide && y < kSide && w.free[CellIndex{x, y}] != 0;
    };
    for (int y = 0; y < kSide; ++y) {
      for (int x = 0; x < kSide; ++x) {
        if (!isFree(x, y)) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || !isFree(x + dx, y + dy)) continue;
            if (dx != 0 && dy != 0 && !(isFree(x + dx, y) && isFree(x, y + dy))) continue;
            const double len = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * kResolution;
            boost::add_edge(static_cast<Vertex>(y * kSide + x),
                            static_cast<Vertex>((y + dy) * kSide + x + dx),
                            len + w.penalty[CellIndex{x + dx, y + dy}], graph);
          }
        }
      }
    }
    return owned;
  }
}

const Graph& boostGraph(Penalty kind) {
  static const std::unique_ptr<Graph> mild = buildBoostGraph(world(Penalty::kMild));
  static const std::unique_ptr<Graph> robot = buildBoostGraph(world(Penalty::kRobot));
  return kind == Penalty::kMild ? *mild : *robot;
}

class OctileHeuristic : public boost::astar_heuristic<Graph, double> {
 public:
  explicit OctileHeuristic(CellIndex goal) : goal_(goal) {}
  double operator()(Vertex v) const {
    const CellIndex c{static_cast<int>(v % kSide), static_cast<int>(v / kSide)};
    return kResolution * haptic_exploration::octileDistanceCells(c, goal_);
  }

 private:
  CellIndex goal_;
};

struct FoundGoal {};
class GoalVisitor : public boost::default_astar_visitor {
 public:
  explicit GoalVisitor(Vertex goal) : goal_(goal) {}
  void examine_vertex(Vertex u, const Graph&) {
    if (u == goal_) throw FoundGoal{};
  }

 private:
  Vertex goal_;
};

// BGL's property maps, allocated once outside the timing (as planPath's workspace is kept).
struct BoostArrays {
  explicit BoostArrays(std::size_t n) : pred(n), dist(n), rank(n), color(n) {}
  std::vector<Vertex> pred;
  std::vector<double> dist;
  std::vector<double> rank;
  std::vector<boost::default_color_type> color;
};
BoostArrays& boostArrays() {
  static BoostArrays arrays(static_cast<std::size_t>(kSide) * kSide);
  return arrays;
}

double boostAStarCost(Penalty kind) {
  const Graph& g = boostGraph(kind);
  const World& w = world(kind);
  const Vertex s = static_cast<Vertex>(w.start.y * kSide + w.start.x);
  const Vertex t = static_cast<Vertex>(w.goal.y * kSide + w.goal.x);
  BoostArrays& a = boostArrays();
  std::vector<Vertex>& pred = a.pred;
  std::vector<double>& dist = a.dist;
  std::vector<double>& rank = a.rank;
  std::vector<boost::default_color_type>& color = a.color;
  try {
    boost::astar_search(
        g, s, OctileHeuristic(w.goal),
        boost::predecessor_map(
            boost::make_iterator_property_map(pred.begin(), boost::get(boost::vertex_index, g)))
            .distance_map(
                boost::make_iterator_property_map(dist.begin(), boost::get(boost::vertex_index, g)))
            .rank_map(
                boost::make_iterator_property_map(rank.begin(), boost::get(boost::vertex_index, g)))
            .color_map(boost::make_iterator_property_map(color.begin(),
                                                         boost::get(boost::vertex_index, g)))
            .visitor(GoalVisitor(t)));
  } catch (const FoundGoal&) {
    return dist[t];
  }
  return std::numeric_limits<double>::infinity();
}

double ourAStarCost(Penalty kind, std::size_t* expansions = nullptr) {
  const World& w = world(kind);
  return haptic_exploration_bench::planBenchmarkQuery(w.free, w.penalty, w.start, w.goal,
                                                      kResolution, expansions);
}

// BGL's path cost, computed once per penalty field: a BGL search right before the timed loop
// would leave the caches full of its graph and slow the first timed iterations.
double boostReferenceCost(Penalty kind) {
  static const double mild = boostAStarCost(Penalty::kMild);
  static const double robot = boostAStarCost(Penalty::kRobot);
  return kind == Penalty::kMild ? mild : robot;
}

void BM_AStar_Ours(benchmark::State& state, Penalty kind) {
  const double reference = boostReferenceCost(kind);
  double cost = 0.0;
  std::size_t expansions = 0;
  for (auto _ : state) {
    cost = ourAStarCost(kind, &expansions);
    benchmark::DoNotOptimize(cost);
  }
  if (std::abs(cost - reference) > 1e-9 * reference) {
    state.SkipWithError("path cost differs from Boost astar_search");
  }
  state.counters["cost"] = cost;
  state.counters["boost_cost"] = reference;
  state.counters["expansions"] = static_cast<double>(expansions);
}
BENCHMARK_CAPTURE(BM_AStar_Ours, mild_penalty, Penalty::kMild)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AStar_Ours, robot_penalty, Penalty::kRobot)->Unit(benchmark::kMillisecond);

// The same query, planPath instantiated in a shared library (bench/astar_bench_plugin.hpp).
void BM_AStar_OursInSharedLibrary(benchmark::State& state, Penalty kind) {
  const double reference = boostReferenceCost(kind);
  const World& w = world(kind);
  double cost = 0.0;
  std::size_t expansions = 0;
  for (auto _ : state) {
    cost = haptic_exploration_bench::planInSharedLibrary(w.free, w.penalty, w.start, w.goal,
                                                         kResolution, &expansions);
    benchmark::DoNotOptimize(cost);
  }
  if (std::abs(cost - reference) > 1e-9 * reference) {
    state.SkipWithError("path cost differs from Boost astar_search");
  }
  state.counters["cost"] = cost;
  state.counters["expansions"] = static_cast<double>(expansions);
}
BENCHMARK_CAPTURE(BM_AStar_OursInSharedLibrary, mild_penalty, Penalty::kMild)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AStar_OursInSharedLibrary, robot_penalty, Penalty::kRobot)
    ->Unit(benchmark::kMillisecond);

void BM_AStar_Boost(benchmark::State& state, Penalty kind) {
  boostGraph(kind);  // built once, outside the timing, as are its property maps
  boostArrays();
  double cost = 0.0;
  for (auto _ : state) {
    cost = boostAStarCost(kind);
    benchmark::DoNotOptimize(cost);
  }
  state.counters["cost"] = cost;
}
BENCHMARK_CAPTURE(BM_AStar_Boost, mild_penalty, Penalty::kMild)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AStar_Boost, robot_penalty, Penalty::kRobot)->Unit(benchmark::kMillisecond);

// One-to-many: the Dijkstra cost field of the whole grid (for eq. 23/26 goal choices).
void BM_Dijkstra_CostToAll(benchmark::State& state) {
  const World& w = world();
  for (auto _ : state) {
    const haptic_exploration::CostField field =
        haptic_exploration::costToAllFrom(w.start, w.free, w.penalty, kResolution);
    benchmark::DoNotOptimize(field.costTo(w.goal));
  }
}
BENCHMARK(BM_Dijkstra_CostToAll)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
