#pragma once
// Monotone bucket queue for label-setting and label-correcting grid searches.
//
// Keys go to a circular array of kBuckets buckets of equal width; buckets pop in increasing
// order and, within one bucket, entries pop in push order (or, when reset() asks for it, last
// in, first out). That is all the order the searches
// need, and it is what makes the queue cheap: a push is one count load and one store, a pop one
// load, nothing is ever sorted, and a bucket stores only values (a key is needed only to place
// an entry; the caller tells a stale entry from its value or from its own state).
//  - Dijkstra is exact when the width is at most the least edge cost: nothing popped from a
//    bucket can improve an entry of the same bucket (reset's `max_width`).
//  - A* with a consistent heuristic re-expands a cell that improves after its expansion and,
//    once the goal pops, empties the goal's bucket before it stops (currentBucketHasMore), so
//    its cost is exact with any width.
//
// The width is span / (kBuckets - kSlack), where span bounds how far above the last popped key a
// push can land (A*: the largest edge cost plus the largest heuristic step). Keys below the
// current bucket (rounding of a consistent heuristic) join it. Keys beyond the window (a span
// bound that was too small, or buckets capped narrower) are not lost: they wait in an overflow
// heap and join their bucket when the window reaches it, so the order holds.
//
// A caller that cannot bound the span up front (A* that evaluates its cells lazily does not know
// the dearest penalty before it meets it) asks reset() to widen on overflow: a key beyond the
// window then doubles the width (pairs of buckets merge, which keeps every entry in the bucket of
// its key) until the key fits or the width would pass max_width; only what is still beyond waits
// in the heap. The queue is then ordered by the width of the moment, which only grows.
//
// Storage: each bucket has kSlots inline slots in one flat array and a count in a small array
// that stays in L1; a bucket with more entries spills into its own vector. Storage is kept
// between searches, the spills up to kSpillKeepBytes together (so a long-lived queue stays
// bounded by its largest search, not by the sum over its buckets of each one's largest spill).
// Last in, first out, the entry last pushed into the bucket being popped is held in a member: it
// is the next to pop (see hold).

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace haptic_exploration {

template <class Value>
class BucketQueue {
 public:
  // Few wide buckets: on the 1000 x 1000 benchmark grid a bucket holds ~20 entries, and pops
  // rarely cross into the next bucket (a branch the predictor loses); 2048 buckets of ~2
  // entries ran 15 % slower, and A* still re-expanded almost no cell.
  static constexpr std::int64_t kBuckets = 256;
  /// Spill storage kept between searches (see releaseOrClearSpills).
  static constexpr std::size_t kSpillKeepBytes = std::size_t{256} << 10;

  /// Empties the queue for keys >= 0 that stay within `span` (> 0, finite) of the last pop, with
  /// buckets no wider than `max_width` (> 0). With `widen_on_overflow`, `span` is only the first
  /// guess: a key beyond the window doubles the width while it stays <= max_width. With
  /// `last_in_first_out`, a bucket's entries pop last pushed first.
  /// @throw std::invalid_argument otherwise.
  void reset(double span, double max_width = std::numeric_limits<double>::infinity(),
             bool widen_on_overflow = false, bool last_in_first_out = false) {
    if (!(span > 0.0 && std::isfinite(span))) {
      throw std::invalid_argument("BucketQueue: span must be finite and > 0");
    }
    if (!(max_width > 0.0)) {
      throw std::invalid_argument("BucketQueue: max_width must be > 0");
    }
    if (slots_.empty()) {
      slots_.resize(static_cast<std::size_t>(kBuckets) * kSlots);
      count_.assign(static_cast<std::size_t>(kBuckets), 0);
      spill_.resize(static_cast<std::size_t>(kBuckets));
    } else {
      std::fill(count_.begin(), count_.end(), 0u);
      if (spilled_) releaseOrClearSpills();
    }
    spilled_ = false;
    held_ = false;
    overflow_.clear();
    far_mode_ = false;
    width_ = std::min(span / static_cast<double>(kBuckets - kSlack), max_width);
    inv_width_ = 1.0 / width_;
    max_width_ = max_width;
    widen_on_overflow_ = widen_on_overflow;
    lifo_ = last_in_first_out;
    current_ = 0;
    cursor_ = 0;
    size_ = 0;
  }

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  double bucketWidth() const { return width_; }
  /// Entries the buckets' spill storage holds room for (kept between searches, bounded: see
  /// releaseOrClearSpills).
  std::size_t spillCapacity() const {
    std::size_t capacity = 0;
    for (const auto& s : spill_) capacity += s.capacity();
    return capacity;
  }

  /// Pushes `value` with `key` >= 0. Precondition: reset() was called.
  [[gnu::always_inline]] inline void push(double key, const Value& value) {
    assert(key >= 0.0 && !slots_.empty());
    // The window starts at bucket 0; a first key far above it waits in the overflow list, and
    // the first pop jumps there.
    const std::int64_t index = bucketIndex(key);
    ++size_;
    if (far_mode_ || index >= kFarIndex) {
      pushOverflow(key, value);
    } else if (index <= current_) {
      if (lifo_) {
        hold(value);
      } else {
        append(value, slot(current_));
      }
    } else if (index - current_ < kBuckets) {
      append(value, slot(index));
    } else if (widen_on_overflow_ && 2.0 * width_ <= max_width_) {
      pushWidening(key, value);
    } else {
      pushOverflow(key, value);
    }
  }

  /// Removes and returns the next value (see the file comment for the order).
  /// Precondition: !empty().
  Value pop() {
    assert(size_ > 0);
    --size_;
    if (held_) {
      held_ = false;
      return held_value_;
    }
    if (currentBucketHasMore()) {
      return lifo_ ? takeLast(slot(current_)) : entry(slot(current_), cursor_++);
    }
    return popBeyondTheBucket();
  }

  /// Whether the next pop comes from the bucket of the last pop. Always false once only keys
  /// beyond any bucket index are left (every bucket is then empty): those pop from the heap in
  /// exact key order.
  bool currentBucketHasMore() const { return held_ || cursor_ < count_[slot(current_)]; }

  /// The value that pops `ahead` pops after the next one (0: the next) if nothing is pushed
  /// before, when it lies in the current or the next bucket (last in, first out: in the current
  /// one); else nullptr. For prefetching what the caller will read for it.
  const Value* peek(std::uint32_t ahead) const {
    const std::size_t b = slot(current_);
    if (lifo_) {
      if (held_) {
        if (ahead == 0) return &held_value_;
        --ahead;
      }
      return ahead < count_[b] ? &entry(b, count_[b] - 1 - ahead) : nullptr;
    }
    const std::uint32_t i = cursor_ + ahead;
    if (i < count_[b]) return &entry(b, i);
    const std::size_t next = slot(current_ + 1);
    const std::uint32_t j = i - count_[b];
    return j < count_[next] ? &entry(next, j) : nullptr;
  }

 private:
  static constexpr std::int64_t kSlack = 8;    // buckets of headroom for rounding
  static constexpr std::uint32_t kSlots = 32;  // inline entries per bucket

  struct Keyed {
    double key;
    Value value;
  };
  struct Later {  // min-heap order of the overflow list
    bool operator()(const Keyed& a, const Keyed& b) const { return a.key > b.key; }
  };

  // Keys of 4e18 bucket widths and more (1e19 at widths of 1, +inf) have no bucket index: they
  // stay in the overflow heap, which pops them in exact key order once nothing else is left.
  static constexpr std::int64_t kFarIndex = 4'000'000'000'000'000'000;
  std::int64_t bucketIndex(double key) const {
    return static_cast<std::int64_t>(std::min(key * inv_width_, static_cast<double>(kFarIndex)));
  }
  // Doubles the width until `key` falls inside the window (or the next doubling would pass
  // max_width), then pushes it. Out of line: it runs a few times per search at most.
  [[gnu::noinline]] void pushWidening(double key, const Value& value) {
    releaseHeld();  // doubleWidth regroups what the current bucket stores
    if (size_ == 1) {
      // Nothing is stored (the first push of a search): doubling only rescales the window, as
      // doubleWidth would with every bucket empty, without its sweep of the buckets.
      const std::size_t done = slot(current_);
      if (count_[done] > kSlots) spill_[done].clear();
      count_[done] = 0;
      cursor_ = 0;
      while (2.0 * width_ <= max_width_ && bucketIndex(key) - current_ >= kBuckets) {
        width_ *= 2.0;
        inv_width_ = 1.0 / width_;
        current_ /= 2;
      }
    }
    while (2.0 * width_ <= max_width_ && bucketIndex(key) - current_ >= kBuckets) doubleWidth();
    const std::int64_t index = bucketIndex(key);
    if (index <= current_) {
      append(value, slot(current_));
    } else if (index - current_ < kBuckets) {
      append(value, slot(index));
    } else {
      pushOverflow(key, value);
    }
  }
  // Bucket i of width w holds keys in [i w, (i + 1) w), so it lies inside bucket i / 2 of width
  // 2 w: the entries move there, the not yet popped part of the current bucket first.
  void doubleWidth() {
    regroup_.clear();
    for (std::int64_t b = current_; b < current_ + kBuckets; ++b) {
      const std::size_t s = slot(b);
      for (std::uint32_t i = b == current_ ? cursor_ : 0; i < count_[s]; ++i) {
        regroup_.push_back(Regrouped{b / 2, entry(s, i)});
      }
      if (count_[s] > kSlots) spill_[s].clear();
      count_[s] = 0;
    }
    width_ *= 2.0;
    inv_width_ = 1.0 / width_;
    current_ /= 2;
    cursor_ = 0;
    for (const Regrouped& e : regroup_) append(e.value, slot(e.index));
    admitOverflow();
  }
  // Each bucket's spill keeps its capacity between searches, so their sum would grow to the sum
  // of every bucket's largest spill ever (a long mission spills into different buckets over
  // time). Above kSpillKeepBytes the spills are freed, so what stays between searches is bounded
  // by that budget, and within a search by that search's own entries.
  void releaseOrClearSpills() {
    if (spillCapacity() * sizeof(Value) > kSpillKeepBytes) {
      for (auto& s : spill_) std::vector<Value>().swap(s);
    } else {
      for (auto& s : spill_) s.clear();
    }
  }
  [[gnu::noinline]] void pushOverflow(double key, const Value& value) {
    overflow_.push_back(Keyed{key, value});
    std::push_heap(overflow_.begin(), overflow_.end(), Later{});
  }
  // The next bucket, or the heap once only far keys are left; out of line, so that pop()'s
  // common case inlines into the search loop.
  [[gnu::noinline]] Value popBeyondTheBucket() {
    if (!far_mode_) advance();
    if (!far_mode_) return lifo_ ? takeLast(slot(current_)) : entry(slot(current_), cursor_++);
    std::pop_heap(overflow_.begin(), overflow_.end(), Later{});
    const Value v = overflow_.back().value;
    overflow_.pop_back();
    return v;
  }
  static std::size_t slot(std::int64_t index) {
    return static_cast<std::size_t>(index & (kBuckets - 1));
  }
  const Value& entry(std::size_t b, std::uint32_t i) const {
    return i < kSlots ? slots_[b * kSlots + i] : spill_[b][i - kSlots];
  }
  // The last entry of bucket b, removed (last-in-first-out order; cursor_ stays 0).
  Value takeLast(std::size_t b) {
    const std::uint32_t i = --count_[b];
    if (i < kSlots) return slots_[b * kSlots + i];
    const Value v = spill_[b].back();
    spill_[b].pop_back();
    return v;
  }
  // Last in, first out, the entry last pushed into the current bucket is the next to pop: it is
  // held in a member instead of the bucket's storage, and the one it replaces is stored. On small
  // windows, where ties put most pushes into the bucket being popped, the entry that pops next
  // then skips the store and the count's round trip through memory (4-6 % of the search time on
  // the MovingAI maps of up to 2^16 cells).
  void hold(const Value& value) {
    releaseHeld();
    held_value_ = value;
    held_ = true;
  }
  void releaseHeld() {
    if (held_) append(held_value_, slot(current_));
    held_ = false;
  }
  // Hidden: a search instantiated in a shared library (a nodelet, the core library) would
  // otherwise call it through the PLT at every push, as it does any function of default
  // visibility that might be interposed.
  [[gnu::visibility("hidden")]] void append(const Value& e, std::size_t b) {
    const std::uint32_t c = count_[b];
    if (c < kSlots) {
      slots_[b * kSlots + c] = e;
    } else {
      spill_[b].push_back(e);
      spilled_ = true;
    }
    count_[b] = c + 1;
  }
  // Buckets from the current one to the next occupied one (circularly), 0 if none is. A scan of
  // the counts: with few buckets most are occupied, and a bitmap kept up to date on every push
  // cost more than it saved.
  std::int64_t distanceToNextOccupied() const {
    for (std::int64_t d = 1; d < kBuckets; ++d) {
      if (count_[slot(current_ + d)] != 0) return d;
    }
    return 0;
  }
  // Empties the exhausted current bucket and moves to the next non-empty one: the next occupied
  // bucket or the bucket of the least overflow key, whichever comes first, so buckets pop in
  // order even when keys overflowed.
  void advance() {
    const std::size_t done = slot(current_);
    if (count_[done] > kSlots) spill_[done].clear();
    count_[done] = 0;
    cursor_ = 0;
    const std::int64_t ahead = distanceToNextOccupied();
    if (overflow_.empty()) {
      assert(ahead != 0);
      current_ += ahead;
      return;
    }
    const std::int64_t least_overflow = bucketIndex(overflow_.front().key);
    if (ahead == 0 && least_overflow >= kFarIndex) {
      far_mode_ = true;  // until reset(): every later push is far as well, or joins the heap
      return;
    }
    current_ = ahead != 0 ? std::min(current_ + ahead, least_overflow) : least_overflow;
    admitOverflow();
  }
  // Overflow entries whose bucket entered the window move in, least key first (a heap: only
  // what is admitted is touched, however long the list).
  void admitOverflow() {
    while (!overflow_.empty()) {
      const std::int64_t index = std::max(bucketIndex(overflow_.front().key), current_);
      if (index >= kFarIndex || index - current_ >= kBuckets) return;
      std::pop_heap(overflow_.begin(), overflow_.end(), Later{});
      append(overflow_.back().value, slot(index));
      overflow_.pop_back();
    }
  }

  std::vector<Value> slots_;               // kSlots per bucket
  std::vector<std::uint32_t> count_;       // entries per bucket (inline and spilled)
  std::vector<std::vector<Value>> spill_;  // entries of a bucket beyond its kSlots
  std::vector<Keyed> overflow_;            // keys beyond the window, a min-heap
  struct Regrouped {
    std::int64_t index;  // bucket index at the doubled width
    Value value;
  };
  std::vector<Regrouped> regroup_;  // doubleWidth's scratch
  bool far_mode_ = false;           // only keys without a bucket index are left
  bool held_ = false;               // held_value_ is the current bucket's last entry (see hold)
  Value held_value_{};
  bool spilled_ = false;  // a bucket spilled since reset()
  double width_ = 1.0;
  double inv_width_ = 1.0;
  double max_width_ = std::numeric_limits<double>::infinity();
  bool widen_on_overflow_ = false;
  bool lifo_ = false;         // pop a bucket's entries last in, first out
  std::int64_t current_ = 0;  // index of the bucket being popped
  std::uint32_t cursor_ = 0;  // next entry of the current bucket
  std::size_t size_ = 0;
};

}  // namespace haptic_exploration
