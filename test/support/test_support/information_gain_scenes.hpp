#pragma once
// Scenes for the information-gain field (eq. 8) and its naive reference: one digital ray per
// (source, target) pair, the same line-of-sight rule, no work shared. The test bounds the
// field's difference from it; the benchmark times it as the anchor.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/exploration/information_gain.hpp"

namespace haptic_exploration::synthetic {

inline constexpr float kUnknownElevation = std::numeric_limits<float>::quiet_NaN();

struct InformationGainScene {
  GridLayer<float> elevation;
  GridLayer<std::uint8_t> traversable;
};

// Known floor (noisy by +-5 mm) where `known`, walls 0.5 m on the arena border, boxes 0.3 m.
inline InformationGainScene informationGainArena() {
  const int w = 140, h = 100;  // 7 m x 5 m = 35 m^2
  InformationGainScene s{GridLayer<float>({0, 0}, w, h, kUnknownElevation),
                         GridLayer<std::uint8_t>({0, 0}, w, h, 0)};
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> noise(-0.005f, 0.005f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool seen = x < 80 || (x < 100 && y < 40);  // about 60 % explored
      if (!seen) continue;
      const bool wall = x == 0 || y == 0 || y == h - 1 || (x == 70 && y > 30);  // + inner wall
      const bool box =
          (x >= 30 && x < 40 && y >= 40 && y < 52) || (x >= 55 && x < 62 && y >= 10 && y < 20);
      float e = noise(rng);
      if (wall) e = 0.5f;
      if (box) e = 0.3f;
      s.elevation[CellIndex{x, y}] = e;
      s.traversable[CellIndex{x, y}] = (wall || box) ? 0 : 1;
    }
  }
  return s;
}

// 2000 x 2000 cells; explored: a 12 m x 8 m room at the centre and a 20 m corridor, 1 m wide.
inline InformationGainScene informationGainBigMap() {
  const int n = 2000;
  InformationGainScene s{GridLayer<float>({-1000, -1000}, n, n, kUnknownElevation),
                         GridLayer<std::uint8_t>({-1000, -1000}, n, n, 0)};
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> noise(-0.005f, 0.005f);
  const auto reveal = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const bool box = ((x / 40) % 3 == 0) && ((y / 40) % 3 == 0) && (x % 40 < 8) && (y % 40 < 8);
        s.elevation[CellIndex{x, y}] = box ? 0.4f : noise(rng);
        s.traversable[CellIndex{x, y}] = box ? 0 : 1;
      }
    }
  };
  reveal(-120, -80, 119, 79);  // 12 m x 8 m room
  reveal(120, -10, 519, 9);    // corridor 20 m x 1 m
  return s;
}

// The anchor: eq. (8) by casting one digital ray per (source, target) pair, with the same
// line-of-sight rule, no sharing of work.
inline GridLayer<float> naiveInformationGain(const InformationGainScene& s,
                                             const InformationGainParams& p) {
  const GridLayer<float> info = cellInformationLayer(s.elevation);
  GridLayer<float> out(s.elevation.origin(), s.elevation.width(), s.elevation.height(), 0.f);
  const double rc = p.sensor_range_m / p.resolution_m;
  const int r = static_cast<int>(std::floor(rc + 1e-9));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const CellIndex src = out.cellAt(i);
    const float ground = s.elevation.data()[i];
    if (!s.traversable.data()[i] || std::isnan(ground)) continue;
    const double z = ground + p.camera_height_m;
    double sum = 0.0;
    for (int ty = -r; ty <= r; ++ty) {
      for (int tx = -r; tx <= r; ++tx) {
        if (tx * tx + ty * ty > rc * rc || (tx == 0 && ty == 0)) continue;
        const CellIndex t{src.x + tx, src.y + ty};
        if (!s.elevation.contains(t) || !std::isnan(s.elevation[t])) continue;
        const double visible = -p.camera_height_m / (std::hypot(tx, ty) * p.resolution_m);
        // Bresenham from the source to the target.
        const int adx = std::abs(tx), ady = std::abs(ty), sx = tx > 0 ? 1 : -1,
                  sy = ty > 0 ? 1 : -1;
        int err = adx - ady, x = 0, y = 0;
        bool seen = true;
        while (true) {
          const int e2 = 2 * err;
          if (e2 > -ady) {
            err -= ady;
            x += sx;
          }
          if (e2 < adx) {
            err += adx;
            y += sy;
          }
          if (x == tx && y == ty) break;
          const float e = s.elevation[CellIndex{src.x + x, src.y + y}];
          if (!std::isnan(e) && (e - z) / (std::hypot(x, y) * p.resolution_m) > visible) {
            seen = false;
            break;
          }
        }
        if (seen) sum += info[t];
      }
    }
    out.data()[i] = static_cast<float>(sum);
  }
  return out;
}

}  // namespace haptic_exploration::synthetic
