#include "haptic_exploration/learning/traversability.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace haptic_exploration {
namespace {

TEST(Traversability, Eq4TruthTable) {
  using G = GeometricTraversability;
  const std::optional<bool> unknown, yes(true), no(false);
  // haptic ground truth wins over everything
  for (const G g : {G::kUnknown, G::kObstacle, G::kTraversable}) {
    for (const auto pred : {unknown, yes, no}) {
      EXPECT_EQ(fusedTraversability(yes, g, pred), 1.0);
      EXPECT_EQ(fusedTraversability(no, g, pred), 0.0);
    }
  }
  // apparent obstacle: the prediction; none (not learned) = untraversable
  EXPECT_EQ(fusedTraversability(unknown, G::kObstacle, yes), 1.0);
  EXPECT_EQ(fusedTraversability(unknown, G::kObstacle, no), 0.0);
  EXPECT_EQ(fusedTraversability(unknown, G::kObstacle, unknown), 0.0);
  // flat or unobserved: 1 whatever the prediction says
  for (const auto pred : {unknown, yes, no}) {
    EXPECT_EQ(fusedTraversability(unknown, G::kTraversable, pred), 1.0);
    EXPECT_EQ(fusedTraversability(unknown, G::kUnknown, pred), 1.0);
  }
}

TEST(Traversability, IntegerGeometryMatchesEnumAndRejectsOthers) {
  EXPECT_EQ(fusedTraversability(std::nullopt, std::int8_t{0}, std::optional<bool>(false)), 0.0);
  EXPECT_EQ(fusedTraversability(std::nullopt, std::int8_t{-1}, std::optional<bool>(false)), 1.0);
  EXPECT_EQ(fusedTraversability(std::nullopt, std::int8_t{1}, std::nullopt), 1.0);
  EXPECT_THROW(fusedTraversability(std::nullopt, std::int8_t{2}, std::nullopt),
               std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
