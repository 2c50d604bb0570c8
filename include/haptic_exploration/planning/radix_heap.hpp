#pragma once
// Monotone priority queue on non-negative double keys (radix heap, Ahuja et al. 1990): the
// queue behind A* with a consistent heuristic and behind Dijkstra, where popped keys never
// decrease. Buckets by the highest bit in which a key differs from the last popped key; each
// entry moves O(64) times at most and usually far less, and the buckets are contiguous vectors
// that keep their capacity between searches (no per-node allocation).

#include <cassert>
#include <cstdint>
#include <cstring>
#include <vector>

namespace haptic_exploration {

template <class Value>
class RadixHeap {
 public:
  RadixHeap() = default;

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  /// Removes all entries; keeps the bucket capacity.
  void clear() {
    for (auto& b : buckets_) b.clear();
    occupied_ = 0;
    size_ = 0;
    last_ = 0;
  }

  /// Pushes `value` with `key` >= 0. A key below the last popped key (floating-point rounding of
  /// a consistent heuristic) is raised to it, so the order is exact up to that rounding.
  void push(double key, Value value) {
    assert(key >= 0.0);
    std::uint64_t k = toBits(key);
    if (k < last_) k = last_;
    insert(Entry{k, value});
    ++size_;
  }

  /// Key of the entry pop() returns next. Precondition: !empty().
  double topKey() {
    refill();
    return fromBits(buckets_[0].back().key);
  }

  /// Removes and returns an entry with the smallest key. Precondition: !empty().
  Value pop() {
    refill();
    const Value v = buckets_[0].back().value;
    buckets_[0].pop_back();
    --size_;
    return v;
  }

 private:
  struct Entry {
    std::uint64_t key;
    Value value;
  };

  static std::uint64_t toBits(double key) {
    std::uint64_t bits;
    std::memcpy(&bits, &key, sizeof bits);  // order-preserving for doubles >= 0
    return bits;
  }
  static double fromBits(std::uint64_t bits) {
    double key;
    std::memcpy(&key, &bits, sizeof key);
    return key;
  }
  int bucketOf(std::uint64_t k) const {
    return k == last_ ? 0 : 64 - __builtin_clzll(k ^ last_);
  }
  void insert(const Entry& e) {
    const int b = bucketOf(e.key);
    buckets_[b].push_back(e);
    if (b > 0) occupied_ |= std::uint64_t{1} << (b - 1);
  }
  void refill() {
    assert(size_ > 0);
    if (!buckets_[0].empty()) return;
    // The lowest non-empty bucket from the occupancy bits, not a scan over 64 vectors (the scan
    // was a fifth of the A* time when a weak heuristic makes A* close most of the grid).
    assert(occupied_ != 0);
    const int i = __builtin_ctzll(occupied_) + 1;
    occupied_ &= occupied_ - 1;
    std::vector<Entry>& from = buckets_[i];
    std::uint64_t m = from[0].key;
    for (const Entry& e : from) m = e.key < m ? e.key : m;
    last_ = m;
    for (const Entry& e : from) insert(e);  // every entry lands in a bucket below i
    from.clear();
  }

  std::vector<Entry> buckets_[65];
  std::uint64_t occupied_ = 0;  // bit b - 1: bucket b (1..64) is non-empty
  std::size_t size_ = 0;
  std::uint64_t last_ = 0;
};

}  // namespace haptic_exploration
