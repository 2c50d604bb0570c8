#include "haptic_exploration/planning/radix_heap.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace haptic_exploration {
namespace {

TEST(RadixHeap, PopsInKeyOrderUnderMonotoneUse) {
  // Dijkstra-like use: every push is >= the last popped key.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> step(0.0, 0.2);
  RadixHeap<int> heap;
  std::vector<std::pair<double, int>> reference;  // mirrored with a sorted vector
  double last = 0.0;
  heap.push(0.0, 0);
  reference.push_back({0.0, 0});
  int next_id = 1;
  while (!heap.empty()) {
    const double top = heap.topKey();
    const int v = heap.pop();
    const auto it = std::min_element(reference.begin(), reference.end());
    EXPECT_DOUBLE_EQ(top, it->first);
    EXPECT_GE(top, last);
    last = top;
    reference.erase(std::find_if(reference.begin(), reference.end(),
                                 [&](const auto& e) { return e.second == v; }));
    if (next_id < 2000) {
      for (int k = 0; k < 3; ++k) {
        const double key = top + step(rng);
        heap.push(key, next_id);
        reference.push_back({key, next_id++});
      }
    }
  }
  EXPECT_TRUE(reference.empty());
}

TEST(RadixHeap, KeysBelowTheLastPopAreRaisedToIt) {
  RadixHeap<int> heap;
  heap.push(1.0, 1);
  EXPECT_EQ(heap.pop(), 1);
  heap.push(0.5, 2);  // rounding of a consistent heuristic: treated as 1.0
  EXPECT_DOUBLE_EQ(heap.topKey(), 1.0);
  EXPECT_EQ(heap.size(), 1u);
  heap.clear();
  EXPECT_TRUE(heap.empty());
}

}  // namespace
}  // namespace haptic_exploration
