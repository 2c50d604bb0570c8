#pragma once
// A dense, bounded window of per-cell values: the exchange format between the sparse quadtree
// map and the algorithms that sweep whole regions (distance transform, A*, information gain).

#include <cassert>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"

namespace haptic_exploration {

/// Row-major dense layer covering cells [origin.x, origin.x + width) x [origin.y, origin.y +
/// height).
template <class T>
class GridLayer {
 public:
  GridLayer() = default;
  /// @throw std::invalid_argument if width or height is negative.
  GridLayer(CellIndex origin, int width, int height, const T& fill = T{})
      : origin_(origin), width_(width), height_(height) {
    if (width < 0 || height < 0) {
      throw std::invalid_argument("GridLayer: width and height must be >= 0, got " +
                                  std::to_string(width) + " x " + std::to_string(height));
    }
    data_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
  }

  CellIndex origin() const { return origin_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }

  bool contains(CellIndex c) const {
    return c.x >= origin_.x && c.y >= origin_.y && c.x - origin_.x < width_ &&
           c.y - origin_.y < height_;
  }
  /// Flat offset of a contained cell.
  std::size_t offset(CellIndex c) const {
    assert(contains(c));
    return static_cast<std::size_t>(c.y - origin_.y) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(c.x - origin_.x);
  }
  CellIndex cellAt(std::size_t offset) const {
    return {origin_.x + static_cast<int>(offset % static_cast<std::size_t>(width_)),
            origin_.y + static_cast<int>(offset / static_cast<std::size_t>(width_))};
  }

  T& operator[](CellIndex c) { return data_[offset(c)]; }
  const T& operator[](CellIndex c) const { return data_[offset(c)]; }
  /// Value at c, or `outside` when c is not in the window.
  T valueOr(CellIndex c, const T& outside) const {
    return contains(c) ? data_[offset(c)] : outside;
  }

  std::vector<T>& data() { return data_; }
  const std::vector<T>& data() const { return data_; }

 private:
  CellIndex origin_{};
  int width_ = 0;
  int height_ = 0;
  std::vector<T> data_;
};

}  // namespace haptic_exploration
