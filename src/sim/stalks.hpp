#pragma once
// Compliant stalks (vegetation): how stiff their springs are for a patch's design force (private
// to the sim target; no Bullet, so unit tests can include it).

#include "haptic_exploration/world/world_description.hpp"

namespace haptic_exploration::sim::detail {

/// The geometric factor c of stalkRootStiffness() (measured: see test/sim/stalks_test.cpp).
constexpr double kStalkForceFactor = 1.0;

/// Root (and inter-segment) spring stiffness [N m/rad] that makes the bumper read the patch's
/// push_force_N. Quasi-statically every stalk the plate bends pushes back in proportion to its
/// stiffness, and the number bent at once is the stalk density times the bumper width times an
/// engagement depth, so F = k * rho * w_bumper * c with rho = 1 / stalk_spacing_m^2 and c a
/// dimensionless geometric factor (per unit stalk height it is engagement depth / lever arm),
/// measured once at the shipped step and stalk geometry.
double stalkRootStiffness(const world::WorldObject& stalks);

}  // namespace haptic_exploration::sim::detail
