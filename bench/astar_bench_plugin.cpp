#include "astar_bench_plugin.hpp"

namespace haptic_exploration_bench {

double planInSharedLibrary(const haptic_exploration::GridLayer<std::uint8_t>& free,
                           const haptic_exploration::GridLayer<float>& penalty,
                           haptic_exploration::CellIndex start, haptic_exploration::CellIndex goal,
                           double resolution_m, std::size_t* expansions) {
  return planBenchmarkQuery(free, penalty, start, goal, resolution_m, expansions);
}

}  // namespace haptic_exploration_bench
