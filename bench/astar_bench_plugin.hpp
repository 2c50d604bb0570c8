#pragma once
// planPath instantiated inside a shared library, as a nodelet or any plugin that plans does:
// there a thread-local variable's address costs a __tls_get_addr call, which the compiler may
// repeat inside an inlined loop (see detail::threadLocalAStar). astar_bench times it beside the
// same query instantiated in the executable.

#include <cstddef>
#include <cstdint>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/grid_layer.hpp"

namespace haptic_exploration_bench {

/// Cost of the optimal path from start to goal inside the layers' extent (+inf without one);
/// `expansions` receives the search's count.
__attribute__((visibility("default"))) double planInSharedLibrary(
    const haptic_exploration::GridLayer<std::uint8_t>& free,
    const haptic_exploration::GridLayer<float>& penalty, haptic_exploration::CellIndex start,
    haptic_exploration::CellIndex goal, double resolution_m, std::size_t* expansions);

}  // namespace haptic_exploration_bench
