#include "haptic_exploration/planning/bucket_queue.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <limits>
#include <stdexcept>
#include <vector>

namespace haptic_exploration {
namespace {

// Dijkstra/A*-like use, mirrored by a plain vector: every push lies in [last pop, last pop +
// max_step]. With span >= max_step the window holds everything; with a span far too small most
// keys go through the overflow list; the order must be exact either way.
void expectExactMonotoneOrder(double span, double max_step, int pushes_per_pop) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> step(0.0, max_step);
  BucketQueue<int> queue;
  queue.reset(span);
  std::vector<std::pair<double, int>> reference;
  queue.push(3.0, 0);
  reference.push_back({3.0, 0});
  int next_id = 1;
  double last = 0.0;
  while (!queue.empty()) {
    const int v = queue.pop();
    const auto it = std::min_element(reference.begin(), reference.end());
    const auto popped = std::find_if(reference.begin(), reference.end(),
                                     [&](const auto& e) { return e.second == v; });
    ASSERT_NE(popped, reference.end());
    ASSERT_EQ(popped->first, it->first) << "popped a key above the smallest";
    ASSERT_GE(popped->first, last);
    last = popped->first;
    reference.erase(popped);
    if (next_id < 3000) {
      for (int k = 0; k < pushes_per_pop; ++k) {
        const double key = last + step(rng);
        queue.push(key, next_id);
        reference.push_back({key, next_id++});
      }
    }
  }
  EXPECT_TRUE(reference.empty());
  EXPECT_EQ(queue.size(), 0u);
}

TEST(BucketQueue, PopsInExactKeyOrderWithinTheSpan) { expectExactMonotoneOrder(0.2, 0.2, 3); }

TEST(BucketQueue, KeysBeyondATooSmallSpanStayInExactOrder) {
  expectExactMonotoneOrder(0.001, 0.2, 3);
}

TEST(BucketQueue, JumpsOverAGapWhenOnlyFarKeysRemain) {
  BucketQueue<int> queue;
  queue.reset(0.1);
  queue.push(1.0, 1);
  queue.push(500.0, 3);
  queue.push(250.0, 2);
  EXPECT_EQ(queue.pop(), 1);
  EXPECT_EQ(queue.pop(), 2);
  EXPECT_EQ(queue.pop(), 3);
  EXPECT_TRUE(queue.empty());
}

TEST(BucketQueue, KeysBelowTheLastPopAreRaisedToIt) {
  BucketQueue<int> queue;
  queue.reset(1.0);
  queue.push(2.0, 1);
  queue.push(2.5, 2);
  EXPECT_EQ(queue.pop(), 1);
  queue.push(1.9999999, 3);  // rounding of a consistent heuristic: treated as 2.0
  EXPECT_EQ(queue.pop(), 3);
  EXPECT_EQ(queue.pop(), 2);
  queue.reset(1.0);  // reuse after a search
  EXPECT_TRUE(queue.empty());
  queue.push(0.5, 4);
  EXPECT_EQ(queue.pop(), 4);
}

TEST(BucketQueue, RejectsABadSpan) {
  BucketQueue<int> queue;
  EXPECT_THROW(queue.reset(0.0), std::invalid_argument);
  EXPECT_THROW(queue.reset(-1.0), std::invalid_argument);
  EXPECT_THROW(queue.reset(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
