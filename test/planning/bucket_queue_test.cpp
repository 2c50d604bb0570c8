#include "haptic_exploration/planning/bucket_queue.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace haptic_exploration {
namespace {

// Dijkstra/A*-like use, mirrored by a plain vector: every push lies in [last pop, last pop +
// max_step]. With span >= max_step the window holds everything, and entries of a bucket pop in
// push order; with a span far too small most keys go through the overflow heap and join their
// bucket in key order. Either way every pop must come from the lowest occupied bucket; with
// `push_order`, the first pushed entry of that bucket (the last pushed one when `lifo`).
void expectBucketOrder(double span, double max_step, int pushes_per_pop, bool push_order,
                       bool lifo = false) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> step(0.0, max_step);
  struct Pushed {
    double key;
    int id;
  };
  BucketQueue<Pushed> queue;
  queue.reset(span, std::numeric_limits<double>::infinity(), false, lifo);
  const double width = queue.bucketWidth();
  const auto bucket = [&](double key) { return static_cast<long long>(std::floor(key / width)); };
  std::vector<Pushed> reference;  // in push order
  queue.push(3.0, {3.0, 0});
  reference.push_back({3.0, 0});
  int next_id = 1;
  while (!queue.empty()) {
    const Pushed popped = queue.pop();
    const double key = popped.key;
    const int v = popped.id;
    long long lowest = std::numeric_limits<long long>::max();
    for (const Pushed& e : reference) lowest = std::min(lowest, bucket(e.key));
    const auto popped_entry = std::find_if(reference.begin(), reference.end(),
                                           [&](const Pushed& e) { return e.id == v; });
    ASSERT_NE(popped_entry, reference.end());
    ASSERT_EQ(key, popped_entry->key);
    ASSERT_EQ(bucket(key), lowest) << "popped out of bucket order";
    if (push_order && !lifo) {  // the first pushed entry of the lowest bucket
      const auto first = std::find_if(reference.begin(), reference.end(),
                                      [&](const Pushed& e) { return bucket(e.key) == lowest; });
      ASSERT_EQ(v, first->id) << "popped out of push order within the bucket";
    }
    if (push_order && lifo) {  // the last pushed entry of the lowest bucket
      const auto last = std::find_if(reference.rbegin(), reference.rend(),
                                     [&](const Pushed& e) { return bucket(e.key) == lowest; });
      ASSERT_EQ(v, last->id) << "popped out of last-in-first-out order within the bucket";
    }
    reference.erase(popped_entry);
    if (next_id < 3000) {
      for (int k = 0; k < pushes_per_pop; ++k) {
        const double pushed = key + step(rng);
        queue.push(pushed, {pushed, next_id});
        reference.push_back({pushed, next_id++});
      }
    }
  }
  EXPECT_TRUE(reference.empty());
  EXPECT_EQ(queue.size(), 0u);
}

TEST(BucketQueue, PopsInBucketOrderWithinTheSpan) { expectBucketOrder(0.2, 0.2, 3, true); }

TEST(BucketQueue, PopsLastInFirstOutWithinABucketWhenAsked) {
  expectBucketOrder(0.2, 0.2, 3, true, true);
}

TEST(BucketQueue, KeysBeyondATooSmallSpanStayInBucketOrder) {
  expectBucketOrder(0.001, 0.2, 3, false);
  expectBucketOrder(0.001, 0.2, 3, false, true);
}

// Buckets capped far narrower than the span (a few dear cells): the far keys wait in the
// overflow heap; each advance looks at its least key only, and the order still holds.
TEST(BucketQueue, ManyFarKeysWaitInTheOverflowHeapInOrder) {
  BucketQueue<int> queue;
  queue.reset(1e6, 0.01);                                                    // a window of 2.48
  for (int i = 0; i < 2000; ++i) queue.push(1000.0 + (i * 7919 % 2000), i);  // far, shuffled
  queue.push(0.5, -1);
  EXPECT_EQ(queue.pop(), -1);
  double last = -1.0;
  for (int i = 0; i < 2000; ++i) {
    const int v = queue.pop();
    const double key = 1000.0 + (v * 7919 % 2000);
    EXPECT_GE(key, last);
    last = key;
  }
  EXPECT_TRUE(queue.empty());
}

TEST(BucketQueue, ABucketBeyondItsInlineSlotsPopsInPushOrder) {
  BucketQueue<int> queue;
  queue.reset(4.0);  // keys 1 and 2 both within the window
  queue.push(1.0, 100);
  for (int i = 0; i < 40; ++i) queue.push(2.0, i);  // one bucket, far more than its slots
  EXPECT_EQ(queue.pop(), 100);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(queue.pop(), i);
    if (i == 10) queue.push(2.0, 200);  // joins the bucket being popped, at its end
  }
  EXPECT_TRUE(queue.currentBucketHasMore());
  EXPECT_EQ(queue.pop(), 200);
  EXPECT_FALSE(queue.currentBucketHasMore());
  EXPECT_TRUE(queue.empty());
}

TEST(BucketQueue, ABucketBeyondItsInlineSlotsPopsLastInFirstOutWhenAsked) {
  BucketQueue<int> queue;
  queue.reset(4.0, std::numeric_limits<double>::infinity(), false, true);
  queue.push(1.0, 100);
  for (int i = 0; i < 40; ++i) queue.push(2.0, i);  // one bucket, far more than its slots
  EXPECT_EQ(queue.pop(), 100);
  for (int i = 39; i >= 20; --i) EXPECT_EQ(queue.pop(), i);
  queue.push(2.0, 200);  // joins the bucket being popped and pops next
  ASSERT_NE(queue.peek(0), nullptr);
  EXPECT_EQ(*queue.peek(0), 200);
  EXPECT_EQ(*queue.peek(1), 19);
  EXPECT_EQ(queue.pop(), 200);
  for (int i = 19; i >= 0; --i) EXPECT_EQ(queue.pop(), i);
  EXPECT_FALSE(queue.currentBucketHasMore());
  EXPECT_TRUE(queue.empty());
  // Reused: the spill of the first search is gone, the order holds again.
  queue.reset(4.0, std::numeric_limits<double>::infinity(), false, true);
  for (int i = 0; i < 40; ++i) queue.push(2.0, i);
  for (int i = 39; i >= 0; --i) EXPECT_EQ(queue.pop(), i);
}

// Last in, first out, the entry pushed last into the bucket being popped is held outside the
// bucket's storage: pushes into that bucket, into later ones and a widening around it keep the
// order, and peek sees the held entry first.
TEST(BucketQueue, TheHeldEntryOfTheCurrentBucketPopsFirstAndSurvivesAWidening) {
  BucketQueue<int> queue;
  queue.reset(1.0, std::numeric_limits<double>::infinity(), true, true);
  const double width = queue.bucketWidth();
  queue.push(0.0, 1);
  EXPECT_TRUE(queue.currentBucketHasMore());  // only the held entry
  EXPECT_EQ(queue.pop(), 1);
  EXPECT_FALSE(queue.currentBucketHasMore());
  queue.push(0.25 * width, 2);  // the current bucket, three times
  queue.push(0.5 * width, 3);
  queue.push(100.0 * width, 4);  // a later bucket
  queue.push(0.75 * width, 5);
  ASSERT_NE(queue.peek(0), nullptr);
  EXPECT_EQ(*queue.peek(0), 5);
  EXPECT_EQ(*queue.peek(1), 3);
  EXPECT_EQ(*queue.peek(2), 2);
  EXPECT_EQ(queue.peek(3), nullptr);
  EXPECT_EQ(queue.pop(), 5);
  queue.push(0.5 * width, 6);
  queue.push(1e4 * width, 7);  // beyond the window: the width doubles until it fits
  EXPECT_GT(queue.bucketWidth(), width);
  queue.push(0.5 * width, 8);
  EXPECT_EQ(queue.size(), 6u);
  for (const int expected : {8, 6, 3, 2, 4, 7}) EXPECT_EQ(queue.pop(), expected);
  EXPECT_TRUE(queue.empty());
  queue.reset(1.0, std::numeric_limits<double>::infinity(), true, true);  // nothing held over
  queue.push(0.5, 9);
  EXPECT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue.pop(), 9);
  EXPECT_TRUE(queue.empty());
}

// A long-lived queue (the explorer's A* keeps one for the whole mission) must not keep the sum
// of every bucket's largest spill: each search below spills 4096 entries into another bucket.
TEST(BucketQueue, SpillStorageKeptBetweenSearchesIsBounded) {
  using Queue = BucketQueue<std::int64_t>;
  constexpr std::size_t kBudgetEntries = Queue::kSpillKeepBytes / sizeof(std::int64_t);
  Queue queue;
  std::size_t most_kept = 0;
  for (int search = 0; search < 64; ++search) {
    queue.reset(256.0);  // width 1: key k goes to bucket k
    const double key = static_cast<double>(search * 3 % 200);
    for (std::int64_t i = 0; i < 4096; ++i) queue.push(key, i);
    for (std::int64_t i = 0; i < 4096; ++i) ASSERT_EQ(queue.pop(), i);
    most_kept = std::max(most_kept, queue.spillCapacity());
  }
  // Kept: at most the budget plus what one search needed, not 64 searches' worth.
  EXPECT_LE(most_kept, kBudgetEntries + 2 * 4096);
  queue.reset(256.0);
  EXPECT_LE(queue.spillCapacity(), kBudgetEntries);
  // Small spills are kept (no allocation per search).
  Queue fresh;
  fresh.reset(256.0);
  for (std::int64_t i = 0; i < 100; ++i) fresh.push(5.0, i);
  for (std::int64_t i = 0; i < 100; ++i) fresh.pop();
  const std::size_t small = fresh.spillCapacity();
  EXPECT_GT(small, 0u);
  fresh.reset(256.0);
  EXPECT_EQ(fresh.spillCapacity(), small);
}

TEST(BucketQueue, PeekSeesTheNextPopsOfThisAndTheNextBucket) {
  BucketQueue<int> queue;
  queue.reset(1000.0, 1.0);  // 1.0 wide buckets
  queue.push(0.1, 1);
  queue.push(0.2, 2);
  queue.push(1.5, 3);
  queue.push(5.5, 4);
  ASSERT_NE(queue.peek(0), nullptr);
  EXPECT_EQ(*queue.peek(0), 1);
  EXPECT_EQ(*queue.peek(1), 2);
  EXPECT_EQ(*queue.peek(2), 3);       // the next bucket
  EXPECT_EQ(queue.peek(3), nullptr);  // two buckets on: not looked for
  EXPECT_EQ(queue.pop(), 1);
  EXPECT_EQ(*queue.peek(0), 2);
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

TEST(BucketQueue, KeysBelowTheCurrentBucketJoinIt) {
  BucketQueue<int> queue;
  queue.reset(1.0);
  queue.push(2.0, 1);
  queue.push(2.5, 2);
  EXPECT_EQ(queue.pop(), 1);
  queue.push(1.5, 3);  // below the bucket of 2.0 (rounding of a consistent heuristic)
  EXPECT_EQ(queue.pop(), 3);
  EXPECT_EQ(queue.pop(), 2);
  queue.reset(1.0);  // reuse after a search
  EXPECT_TRUE(queue.empty());
  queue.push(0.5, 4);
  EXPECT_EQ(queue.pop(), 4);
}

TEST(BucketQueue, MaxWidthCapsTheBuckets) {
  BucketQueue<int> queue;
  queue.reset(100.0, 0.01);
  EXPECT_DOUBLE_EQ(queue.bucketWidth(), 0.01);
  queue.reset(1.0);
  EXPECT_DOUBLE_EQ(queue.bucketWidth(), 1.0 / (BucketQueue<int>::kBuckets - 8));
  // 0.01 buckets: push order within a bucket, bucket order across.
  queue.reset(100.0, 0.01);
  queue.push(0.004, 3);
  queue.push(0.016, 1);
  queue.push(0.012, 2);
  EXPECT_EQ(queue.pop(), 3);
  EXPECT_EQ(queue.pop(), 1);
  EXPECT_EQ(queue.pop(), 2);
}

// Keys of 1e19 bucket widths and more have no bucket index: they must still pop in key order
// (Dijkstra closes a cell on its first pop), after every ordinary key.
// Widening on overflow: a key beyond the window doubles the width (never past max_width), and
// every pop still comes from the lowest occupied bucket at the width of the moment.
void expectWideningKeepsTheBucketOrder(bool lifo) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  struct Pushed {
    double key;
    int id;
  };
  BucketQueue<Pushed> queue;
  queue.reset(0.01, 0.05, true, lifo);
  const double first_width = queue.bucketWidth();
  std::vector<Pushed> reference;
  queue.push(1.0, {1.0, 0});
  reference.push_back({1.0, 0});
  int next_id = 1;
  while (!queue.empty()) {
    const Pushed popped = queue.pop();
    const double width = queue.bucketWidth();
    ASSERT_LE(width, 0.05);
    const auto bucket = [&](double key) { return static_cast<long long>(std::floor(key / width)); };
    long long lowest = std::numeric_limits<long long>::max();
    for (const Pushed& e : reference) lowest = std::min(lowest, bucket(e.key));
    ASSERT_EQ(bucket(popped.key), lowest) << "popped out of bucket order at width " << width;
    reference.erase(std::find_if(reference.begin(), reference.end(),
                                 [&](const Pushed& e) { return e.id == popped.id; }));
    if (next_id < 3000) {
      for (int k = 0; k < 2; ++k) {
        // Mostly short steps, now and then one far beyond the first window (or any window).
        const double r = u(rng);
        const double pushed = popped.key + (r < 0.9    ? 0.01 * u(rng)
                                            : r < 0.99 ? 5.0 * u(rng)
                                                       : 1e3);
        queue.push(pushed, {pushed, next_id});
        reference.push_back({pushed, next_id++});
      }
    }
  }
  EXPECT_GT(queue.bucketWidth(), first_width);
  EXPECT_LE(queue.bucketWidth(), 0.05);
}

TEST(BucketQueue, WideningOnOverflowKeepsTheBucketOrder) {
  expectWideningKeepsTheBucketOrder(false);
}

TEST(BucketQueue, WideningOnOverflowKeepsTheBucketOrderLastInFirstOut) {
  expectWideningKeepsTheBucketOrder(true);
}

TEST(BucketQueue, KeysBeyondAnyBucketIndexPopInKeyOrder) {
  BucketQueue<int> queue;
  queue.reset(1.0, 1.0);  // 1/248 wide buckets
  queue.push(3e30, 3);
  queue.push(1.0, 0);
  queue.push(1e30, 1);
  queue.push(std::numeric_limits<double>::infinity(), 4);
  queue.push(2e30, 2);
  EXPECT_EQ(queue.pop(), 0);
  EXPECT_EQ(queue.pop(), 1);
  queue.push(1.5e30, 5);  // pushed while only far keys are left: joins them in key order
  EXPECT_FALSE(queue.currentBucketHasMore());
  EXPECT_EQ(queue.pop(), 5);
  EXPECT_EQ(queue.pop(), 2);
  EXPECT_EQ(queue.pop(), 3);
  EXPECT_EQ(queue.pop(), 4);
  EXPECT_TRUE(queue.empty());
  queue.reset(1.0);  // and back to buckets
  queue.push(0.5, 7);
  EXPECT_EQ(queue.pop(), 7);
}

TEST(BucketQueue, HugeAndInfiniteKeysStayLast) {
  BucketQueue<int> queue;
  queue.reset(1.0);
  queue.push(std::numeric_limits<double>::infinity(), 3);
  queue.push(1e300, 2);
  queue.push(5.0, 1);
  EXPECT_EQ(queue.pop(), 1);
  EXPECT_EQ(queue.size(), 2u);
  queue.pop();
  queue.pop();
  EXPECT_TRUE(queue.empty());
}

TEST(BucketQueue, RejectsABadSpanOrWidth) {
  BucketQueue<int> queue;
  EXPECT_THROW(queue.reset(0.0), std::invalid_argument);
  EXPECT_THROW(queue.reset(-1.0), std::invalid_argument);
  EXPECT_THROW(queue.reset(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(queue.reset(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(queue.reset(1.0, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
