#pragma once

#include <cstdint>

namespace haptic_exploration {

/// An 8-bit sRGB colour, as cameras and PointCloud2 "rgb" fields carry it.
struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

constexpr bool operator==(Rgb8 a, Rgb8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
constexpr bool operator!=(Rgb8 a, Rgb8 b) { return !(a == b); }

}  // namespace haptic_exploration
