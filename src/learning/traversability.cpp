#include "haptic_exploration/learning/traversability.hpp"

#include <stdexcept>
#include <string>

namespace haptic_exploration {

double fusedTraversability(std::optional<bool> p_haptic, std::int8_t p_geom,
                           std::optional<bool> p_predict) {
  if (p_geom < -1 || p_geom > 1) {
    throw std::invalid_argument("fusedTraversability: p_geom = " + std::to_string(p_geom) +
                                " must be -1 (unknown), 0 or 1");
  }
  return fusedTraversability(p_haptic, static_cast<GeometricTraversability>(p_geom), p_predict);
}

}  // namespace haptic_exploration
