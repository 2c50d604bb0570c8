#pragma once
// The D435 error model (sim/d435_noise.hpp) on the organised clouds synthetic::render delivers
// with keep_invalid = true, for the map tests and the map benchmark: the simulated camera's model,
// seeded from the caller's generator. Links haptic_exploration::sim.

#include <cstdint>
#include <random>

#include "haptic_exploration/map/colored_point_cloud.hpp"
#include "haptic_exploration/sim/d435_noise.hpp"

namespace haptic_exploration::synthetic {

/// The model with every error at full strength, heavier than the simulated camera's defaults: the
/// map's own noise bound b = 0.005 /m, 1 % stereo mismatches, 60 % of the edge pixels flying, so
/// that about a quarter of bench/map_bench's points go through the map's rejection paths.
struct D435NoiseOptions : sim::D435NoiseParams {
  D435NoiseOptions() {
    sigma_range2_per_m = 0.005;
    mismatch_fraction = 0.01;
    edge_flying_fraction = 0.6;
    edge_hole_fraction = 0.3;
  }
};

/// The organised cloud `exact` (width x height pixels, optical frame) as a D435 would return it;
/// draws the frame's seed from `rng`, so successive calls give independent frames.
/// @throw std::invalid_argument if exact does not hold width * height points.
inline ColoredPointCloud applyD435Noise(const ColoredPointCloud& exact, int width, int height,
                                        const D435NoiseOptions& o, std::mt19937& rng) {
  const std::uint64_t seed = (static_cast<std::uint64_t>(rng()) << 32) | rng();
  return sim::D435Noise(o).apply(exact, width, height, seed);
}

}  // namespace haptic_exploration::synthetic
