#pragma once
// Compliant stalks (vegetation): how stiff their springs are for a patch's design force (private
// to the sim target; no Bullet, so unit tests can include it).

#include "haptic_exploration/world/world_description.hpp"

namespace haptic_exploration::sim::detail {

/// The geometric factor c of stalkRootStiffness(), measured with the push reflex's command
/// (ReflexParams::push_speed_mps = 0.05 m/s, Sec. 5.1) on the shipped patches of
/// worlds/outdoor_terrains.yaml (stalk_diameter_m 0.01) at the shipped step (1/300 s): the bumper
/// then reads the design force within ~10 % whatever the heading the robot pushes in
/// (test/sim/outdoor_push_test.cpp, docs/performance.md). Thinner stalks slip past the plate's
/// edge sooner: at 0.008 m the same patch reads ~27 % less.
constexpr double kStalkForceFactor = 0.64;

/// Root (and inter-segment) spring stiffness [N m/rad] that makes the bumper read the patch's
/// push_force_N. Quasi-statically every stalk the plate bends pushes back in proportion to its
/// stiffness, and the number bent at once is the stalk density times the bumper width times an
/// engagement depth, so F = k * rho * w_bumper * c with rho = 1 / stalk_spacing_m^2 and c a
/// dimensionless geometric factor (per unit stalk height it is engagement depth / lever arm),
/// measured once at the shipped step and stalk geometry. Only the plate touches the stalks, at its
/// bottom edge (5 cm above the floor): a stalk bends about its root until it slips under the
/// plate, so the engagement depth is set by the plate rather than by the stalk's height.
double stalkRootStiffness(const world::WorldObject& stalks);

}  // namespace haptic_exploration::sim::detail
