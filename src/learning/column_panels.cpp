#include "haptic_exploration/learning/detail/column_panels.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace haptic_exploration {
namespace detail {
namespace {
constexpr std::size_t kCacheLine = 64;
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}  // namespace

void ColumnPanels::Free::operator()(float* p) const noexcept { std::free(p); }

ColumnPanels::Panel ColumnPanels::allocate(std::size_t rows) {
  const std::size_t bytes = rows * kWidth * sizeof(float);
  const std::size_t align = bytes >= kHugePage ? kHugePage : kCacheLine;
  const std::size_t padded = (bytes + align - 1) / align * align;  // aligned_alloc's contract
  void* memory = std::aligned_alloc(align, std::max(padded, align));
  if (memory == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (align == kHugePage) madvise(memory, padded, MADV_HUGEPAGE);  // advice only: may be ignored
#endif
  std::memset(memory, 0, padded);
  return Panel(static_cast<float*>(memory));
}

void ColumnPanels::reserve(std::size_t rows, std::size_t cols) {
  const std::size_t wanted_panels = (cols + kWidth - 1) / kWidth;
  if (rows > rows_) {
    // Build the grown copy completely before swapping it in, so a bad_alloc changes nothing.
    std::vector<Panel> grown;
    grown.reserve(std::max(wanted_panels, panels_.size()));
    for (const Panel& old : panels_) {
      grown.push_back(allocate(rows));
      std::memcpy(grown.back().get(), old.get(), rows_ * kWidth * sizeof(float));
    }
    while (grown.size() < wanted_panels) grown.push_back(allocate(rows));
    panels_.swap(grown);
    rows_ = rows;
    return;
  }
  if (wanted_panels > panels_.size()) {
    panels_.reserve(wanted_panels);  // the push_backs below cannot throw then
    std::vector<Panel> added;
    for (std::size_t p = panels_.size(); p < wanted_panels; ++p) added.push_back(allocate(rows_));
    for (Panel& p : added) panels_.push_back(std::move(p));
  }
}

ColumnPanels::ColumnPanels(const ColumnPanels& other) : rows_(other.rows_) {
  panels_.reserve(other.panels_.size());
  for (const Panel& p : other.panels_) {
    panels_.push_back(allocate(rows_));
    std::memcpy(panels_.back().get(), p.get(), rows_ * kWidth * sizeof(float));
  }
}

ColumnPanels& ColumnPanels::operator=(const ColumnPanels& other) {
  if (this != &other) {
    ColumnPanels copy(other);
    *this = std::move(copy);
  }
  return *this;
}

}  // namespace detail
}  // namespace haptic_exploration
