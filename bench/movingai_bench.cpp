// MovingAI grid benchmarks (test/data/movingai/, see its README): every scenario of every map
// through both planPath overloads (window = the map; unbounded, passable false off the map) with
// zero penalty and 1 m cells, and through Boost Graph Library's astar_search on the same graph
// with the same octile heuristic. Before any timing, every cost is checked against the
// scenario's optimal length (within the file's printed precision, at least 1e-5); the program
// exits 1 on any mismatch. One benchmark iteration = all scenarios of one map.
//
//   taskset -c 1 ./build/bench/movingai_bench --benchmark_repetitions=5
//       --benchmark_enable_random_interleaving=true    (one line)
// Interleaved repetitions let ours and BGL sample the same phases of a machine whose speed
// varies over seconds (docs/performance.md, "This machine's two speeds").
// The data folder defaults to the source tree's; the first argument that is not a
// --benchmark flag replaces it.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/astar_search.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "haptic_exploration/planning/astar.hpp"
#include "test_support/movingai.hpp"

namespace {

using haptic_exploration::CellIndex;
using haptic_exploration::PlanStatus;
namespace movingai = haptic_exploration::movingai;

constexpr double kResolution = 1.0;

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                    boost::property<boost::edge_weight_t, double>>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;

// One map: its grid, scenarios, the BGL graph and BGL's property maps, built once.
struct Case {
  movingai::Map map;
  std::vector<movingai::Scenario> scenarios;
  std::unique_ptr<Graph> graph;
  std::vector<Vertex> pred;
  std::vector<double> dist;
  std::vector<double> rank;
  std::vector<boost::default_color_type> color;
};

std::unique_ptr<Graph> buildGraph(const movingai::Map& m) {
  auto graph = std::make_unique<Graph>(static_cast<std::size_t>(m.width) * m.height);
  for (int y = 0; y < m.height; ++y) {
    for (int x = 0; x < m.width; ++x) {
      if (!m.passable({x, y})) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx == 0 && dy == 0) || !m.passable({x + dx, y + dy})) continue;
          if (dx != 0 && dy != 0 && !(m.passable({x + dx, y}) && m.passable({x, y + dy}))) continue;
          boost::add_edge(static_cast<Vertex>(y * m.width + x),
                          static_cast<Vertex>((y + dy) * m.width + x + dx),
                          (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * kResolution, *graph);
        }
      }
    }
  }
  return graph;
}

// The heuristic planPath uses: octile distance times the cell size.
class OctileHeuristic : public boost::astar_heuristic<Graph, double> {
 public:
  OctileHeuristic(CellIndex goal, int width) : goal_(goal), width_(width) {}
  double operator()(Vertex v) const {
    const CellIndex c{static_cast<int>(v % width_), static_cast<int>(v / width_)};
    return kResolution * haptic_exploration::octileDistanceCells(c, goal_);
  }

 private:
  CellIndex goal_;
  int width_;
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

double boostCost(Case& c, const movingai::Scenario& s) {
  const Graph& g = *c.graph;
  const int w = c.map.width;
  const Vertex from = static_cast<Vertex>(s.start.y * w + s.start.x);
  const Vertex to = static_cast<Vertex>(s.goal.y * w + s.goal.x);
  const auto index = boost::get(boost::vertex_index, g);
  try {
    boost::astar_search(
        g, from, OctileHeuristic(s.goal, w),
        boost::predecessor_map(boost::make_iterator_property_map(c.pred.begin(), index))
            .distance_map(boost::make_iterator_property_map(c.dist.begin(), index))
            .rank_map(boost::make_iterator_property_map(c.rank.begin(), index))
            .color_map(boost::make_iterator_property_map(c.color.begin(), index))
            .visitor(GoalVisitor(to)));
  } catch (const FoundGoal&) {
    return c.dist[to];
  }
  return std::numeric_limits<double>::infinity();
}

double windowCost(const Case& c, const movingai::Scenario& s) {
  const auto passable = [&](CellIndex x) { return c.map.passable(x); };
  const auto zero = [](CellIndex) { return 0.0; };
  const haptic_exploration::PlanResult r = haptic_exploration::planPath(
      s.start, s.goal, kResolution, passable, zero,
      haptic_exploration::SearchWindow{{0, 0}, c.map.width, c.map.height});
  return r.status == PlanStatus::kOk ? r.cost : std::numeric_limits<double>::infinity();
}

double unboundedCost(const Case& c, const movingai::Scenario& s) {
  const auto passable = [&](CellIndex x) { return c.map.passable(x); };
  const auto zero = [](CellIndex) { return 0.0; };
  const haptic_exploration::PlanResult r =
      haptic_exploration::planPath(s.start, s.goal, kResolution, passable, zero);
  return r.status == PlanStatus::kOk ? r.cost : std::numeric_limits<double>::infinity();
}

std::vector<std::unique_ptr<Case>>& cases() {
  static std::vector<std::unique_ptr<Case>> all;
  return all;
}

void loadCases(const std::string& dir) {
  std::vector<std::filesystem::path> maps;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".map") maps.push_back(entry.path());
  }
  std::sort(maps.begin(), maps.end());
  for (const auto& path : maps) {
    const std::string scen = path.string() + ".scen";
    if (!std::filesystem::exists(scen)) continue;
    auto c = std::make_unique<Case>();
    c->map = movingai::loadMap(path.string());
    c->scenarios = movingai::loadScenarios(scen);
    c->graph = buildGraph(c->map);
    const std::size_t n = boost::num_vertices(*c->graph);
    c->pred.resize(n);
    c->dist.resize(n);
    c->rank.resize(n);
    c->color.resize(n);
    cases().push_back(std::move(c));
  }
}

// Every scenario, every solver, against the file's optimal length. Returns the mismatches.
int checkAll() {
  int bad = 0;
  for (const auto& c : cases()) {
    for (const movingai::Scenario& s : c->scenarios) {
      const double got[3] = {windowCost(*c, s), unboundedCost(*c, s), boostCost(*c, s)};
      static const char* const kNames[3] = {"planPath(window)", "planPath(unbounded)",
                                            "boost::astar_search"};
      for (int k = 0; k < 3; ++k) {
        if (!(std::abs(got[k] - s.optimal_length) <= s.tolerance)) {
          std::fprintf(stderr,
                       "MISMATCH %s: %s (%d,%d)->(%d,%d) cost %.8f, optimal %.8f (tolerance %g)\n",
                       c->map.name.c_str(), kNames[k], s.start.x, s.start.y, s.goal.x, s.goal.y,
                       got[k], s.optimal_length, s.tolerance);
          ++bad;
        }
      }
    }
  }
  return bad;
}

template <class Solve>
void runAll(benchmark::State& state, Case* c, Solve solve) {
  double total = 0.0;
  for (auto _ : state) {
    total = 0.0;
    for (const movingai::Scenario& s : c->scenarios) total += solve(*c, s);
    benchmark::DoNotOptimize(total);
  }
  state.counters["scenarios"] = static_cast<double>(c->scenarios.size());
  state.counters["cells"] = static_cast<double>(c->map.width) * c->map.height;
  state.counters["total_length"] = total;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::string dir = std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/test/data/movingai";
  if (argc > 1) dir = argv[1];
  try {
    loadCases(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "movingai_bench: %s\n", e.what());
    return 1;
  }
  if (cases().empty()) {
    std::fprintf(stderr, "movingai_bench: no .map with a .map.scen in %s\n", dir.c_str());
    return 1;
  }
  std::size_t scenarios = 0;
  for (const auto& c : cases()) scenarios += c->scenarios.size();
  if (const int bad = checkAll(); bad != 0) {
    std::fprintf(stderr, "movingai_bench: %d costs differ from the optimal lengths\n", bad);
    return 1;
  }
  std::fprintf(stderr, "movingai_bench: %zu scenarios on %zu maps, all three solvers optimal\n",
               scenarios, cases().size());
  for (const auto& c : cases()) {
    Case* const p = c.get();
    benchmark::RegisterBenchmark(("BM_MovingAi_Window/" + p->map.name).c_str(),
                                 [p](benchmark::State& s) { runAll(s, p, windowCost); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_MovingAi_Unbounded/" + p->map.name).c_str(),
                                 [p](benchmark::State& s) { runAll(s, p, unboundedCost); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_MovingAi_Boost/" + p->map.name).c_str(),
                                 [p](benchmark::State& s) { runAll(s, p, boostCost); })
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
