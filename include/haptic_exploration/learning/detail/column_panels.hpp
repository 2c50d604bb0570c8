#pragma once
// Storage of a rows x cols matrix of floats as panels of kWidth = 16 columns (one 64-byte cache
// line per row and panel), each panel row-major: element (r, c) lives at
// panel(c / 16)[r * 16 + c % 16].
//
// Why float: IncrementalPosterior's hot loop is one matrix-vector product over all rows, which is
// memory-bound, so the bytes per entry set its speed; the products and sums are in double but
// for a new sample's pass (incremental_posterior.hpp states the resulting error bounds).
// Why not a plain Eigen matrix: column-major streams the output vector once per column
// (the m-vector does not stay in L2 at m = 100k); row-major with a padded row stride reads
// partial rows, which this machine's prefetchers serve at a third of the bandwidth whenever the
// stride exceeds the used width by ~25 % (docs/performance.md). Panels read only full cache
// lines, and appending a column never moves data: it fills the last panel or adds a new one.
//
// Memory is zero-filled when allocated (a row never holds garbage that a zero weight could turn
// into NaN) and, on Linux, advised for transparent huge pages when a panel spans 2 MiB or more
// (fewer TLB misses while streaming: ~10 % on the refresh).

#include <cstddef>
#include <memory>
#include <vector>

namespace haptic_exploration {
namespace detail {

class ColumnPanels {
 public:
  static constexpr std::size_t kWidth = 16;

  ColumnPanels() = default;
  ColumnPanels(const ColumnPanels& other);
  ColumnPanels& operator=(const ColumnPanels& other);
  ColumnPanels(ColumnPanels&&) noexcept = default;
  ColumnPanels& operator=(ColumnPanels&&) noexcept = default;
  ~ColumnPanels() = default;

  /// Grows to at least `rows` x `cols` (never shrinks), keeping every stored value; new entries
  /// are 0. Rows grow by reallocating every panel (callers grow geometrically); columns grow
  /// by adding panels, without touching the existing ones. @throw std::bad_alloc.
  void reserve(std::size_t rows, std::size_t cols);

  std::size_t rowCapacity() const { return rows_; }
  std::size_t columnCapacity() const { return panels_.size() * kWidth; }
  std::size_t panelCount() const { return panels_.size(); }

  /// Panel p: rowCapacity() x kWidth floats, row-major, 64-byte aligned.
  float* panel(std::size_t p) { return panels_[p].get(); }
  const float* panel(std::size_t p) const { return panels_[p].get(); }

  float& operator()(std::size_t r, std::size_t c) {
    return panels_[c / kWidth][r * kWidth + c % kWidth];
  }
  float operator()(std::size_t r, std::size_t c) const {
    return panels_[c / kWidth][r * kWidth + c % kWidth];
  }

 private:
  struct Free {
    void operator()(float* p) const noexcept;
  };
  using Panel = std::unique_ptr<float[], Free>;
  static Panel allocate(std::size_t rows);

  std::vector<Panel> panels_;
  std::size_t rows_ = 0;
};

}  // namespace detail
}  // namespace haptic_exploration
