#include "astar_bench_plugin.hpp"

#include <limits>

#include "haptic_exploration/planning/astar.hpp"

namespace haptic_exploration_bench {

double planInSharedLibrary(const haptic_exploration::GridLayer<std::uint8_t>& free,
                           const haptic_exploration::GridLayer<float>& penalty,
                           haptic_exploration::CellIndex start, haptic_exploration::CellIndex goal,
                           double resolution_m, std::size_t* expansions) {
  using haptic_exploration::CellIndex;
  // The same functors as astar_bench's ourAStarCost.
  const auto passable = [&](CellIndex c) { return free.valueOr(c, 0) != 0; };
  const auto enter = [&](CellIndex c) { return static_cast<double>(penalty[c]); };
  const haptic_exploration::PlanResult r = haptic_exploration::planPath(
      start, goal, resolution_m, passable, enter, haptic_exploration::windowOf(free));
  if (expansions != nullptr) *expansions = r.expansions;
  return r.status == haptic_exploration::PlanStatus::kOk ? r.cost
                                                         : std::numeric_limits<double>::infinity();
}

}  // namespace haptic_exploration_bench
