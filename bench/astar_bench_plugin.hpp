#pragma once
// planPath instantiated inside a shared library, as a nodelet or any plugin that plans does:
// there a thread-local variable's address costs a __tls_get_addr call, which the compiler may
// repeat inside an inlined loop (see detail::threadLocalAStar). astar_bench times it beside the
// same query instantiated in the executable.

#include <cstddef>
#include <cstdint>
#include <limits>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/planning/astar.hpp"

namespace haptic_exploration_bench {

// The benchmark's query: the optimal path from start to goal inside the layers' extent, cost
// +inf without one; `expansions` (if not null) receives the search's count. Internal linkage on
// purpose: the executable and the shared library each compile their own copy, so neither calls
// the other's (an inline function of default visibility would be one symbol for both).
namespace {
double planBenchmarkQuery(const haptic_exploration::GridLayer<std::uint8_t>& free,
                          const haptic_exploration::GridLayer<float>& penalty,
                          haptic_exploration::CellIndex start, haptic_exploration::CellIndex goal,
                          double resolution_m, std::size_t* expansions) {
  using haptic_exploration::CellIndex;
  const auto passable = [&](CellIndex c) { return free.valueOr(c, 0) != 0; };
  const auto enter = [&](CellIndex c) { return static_cast<double>(penalty[c]); };
  const haptic_exploration::PlanResult r = haptic_exploration::planPath(
      start, goal, resolution_m, passable, enter, haptic_exploration::windowOf(free));
  if (expansions != nullptr) *expansions = r.expansions;
  return r.status == haptic_exploration::PlanStatus::kOk ? r.cost
                                                         : std::numeric_limits<double>::infinity();
}
}  // namespace

/// planBenchmarkQuery, instantiated in the shared library astar_bench_plugin.
__attribute__((visibility("default"))) double planInSharedLibrary(
    const haptic_exploration::GridLayer<std::uint8_t>& free,
    const haptic_exploration::GridLayer<float>& penalty, haptic_exploration::CellIndex start,
    haptic_exploration::CellIndex goal, double resolution_m, std::size_t* expansions);

}  // namespace haptic_exploration_bench
