#pragma once
// Fusion of the haptic, geometric and learned traversability, eq. (4) of the paper.

#include <cstdint>
#include <optional>

namespace haptic_exploration {

/// p_geom as the exteroceptive module reports it (eq. 5), with "unobserved".
enum class GeometricTraversability : std::int8_t {
  kUnknown = -1,     ///< cell not observed
  kObstacle = 0,     ///< apparent obstacle, p_geom = 0
  kTraversable = 1,  ///< p_geom = 1
};

/// eq. (4): p_haptic if known; else, for an apparent obstacle (p_geom = 0), p_predict (an
/// unlearned or absent prediction counts as untraversable, Sec. 4.3); else 1 (flat or
/// unobserved cells: p_unobserved = 1 so the robot may walk into what hides behind a curtain).
/// Returns the traversability p_hat in {0, 1}.
inline double fusedTraversability(std::optional<bool> p_haptic, GeometricTraversability p_geom,
                                  std::optional<bool> p_predict) {
  if (p_haptic) return *p_haptic ? 1.0 : 0.0;
  if (p_geom == GeometricTraversability::kObstacle) return p_predict.value_or(false) ? 1.0 : 0.0;
  return 1.0;
}

/// The same with p_geom as an integer: -1 unknown, 0 obstacle, 1 traversable (others throw).
/// @throw std::invalid_argument if p_geom is not -1, 0 or 1.
double fusedTraversability(std::optional<bool> p_haptic, std::int8_t p_geom,
                           std::optional<bool> p_predict);

}  // namespace haptic_exploration
