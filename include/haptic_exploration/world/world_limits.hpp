#pragma once
// The budgets a world must stay within before anything is built from it. Every size or count
// below multiplies into an allocation or a build loop (the floor mesh, Bullet bodies, cloth
// nodes, the reachable-area grid); a world file beyond them would overflow an index, exhaust
// memory or take hours to build, so it is refused up front with the key and the limit. Each
// limit sits one to two orders of magnitude above the shipped worlds (worlds/*.yaml: a 20 m
// ground, 26 objects, 260-node curtains, 460-stalk patches, 35 m^2 of sections).

#include <cstddef>

#include "haptic_exploration/world/world_description.hpp"

namespace haptic_exploration::world {

/// Side of the ground [m]. The floor mesh has ceil(size / 2 m)^2 tiles: 10^4 at this limit (a
/// 131070 m ground would need 4.3e9, past int vertex indices), and the ground box's float
/// coordinates keep millimetres within it.
constexpr double kMaxGroundSize_m = 200.0;
/// Objects in one world: each is a Bullet body (or a patch of them) and a mesh the camera
/// rasterizes every frame.
constexpr std::size_t kMaxObjects = 1000;
/// Any extent of an object and any coordinate of its position [m]: nothing larger fits on the
/// largest ground.
constexpr double kMaxObjectExtent_m = kMaxGroundSize_m;
/// Smallest cloth node spacing [m]: below 1 cm the soft body's links are shorter than the
/// bumper plate is thick, and its node count grows as 1 / spacing^2.
constexpr double kMinClothNodeSpacing_m = 0.01;
/// Nodes of one cloth sheet (ceil(width / spacing + 1) * ceil(height / spacing + 1), at least
/// 3 a side, as the builder makes it): the soft-body solver's cost per step grows with them and
/// its collision clusters with their square. A 1 x 0.6 m curtain at 5 cm has 273.
constexpr std::size_t kMaxClothNodes = 5000;
/// Cloth nodes of all sheets together.
constexpr std::size_t kMaxClothNodesTotal = 20000;
/// Smallest stalk spacing and stalk diameter [m]: stalks are grown on a jittered grid of this
/// spacing, and a stalk thinner than 2 mm tunnels through the bumper plate at the physics step.
constexpr double kMinStalkSpacing_m = 0.01;
constexpr double kMinStalkDiameter_m = 0.002;
/// Largest stalk diameter [m] and stalk height [m]: a stalk is a thin compliant chain.
constexpr double kMaxStalkDiameter_m = 0.1;
constexpr double kMaxStalkHeight_m = 3.0;
/// Stalk segments (Bullet rigid bodies, each with a spring constraint) of all patches together:
/// floor(x / spacing) * floor(y / spacing) * segments per patch. The dense grass patch has 920.
constexpr std::size_t kMaxStalkBodies = 20000;
/// Sum over the section pieces of their bounding-box areas [m^2]: reachableFloorArea_m2() tests
/// every 2 cm cell of each box against every rigid object (6.25e6 cells at this limit).
constexpr double kMaxSectionsBoundingArea_m2 = 2500.0;
/// Vertices of one section polygon (each cell test walks them all).
constexpr std::size_t kMaxPolygonVertices = 1000;
/// Smallest area of one section piece (box or polygon) [m^2], a 1 cm square: a piece of
/// collinear or repeated points encloses no floor, and a section of such pieces has no
/// reachable area to divide its explored area by. The world loader refuses smaller pieces.
constexpr double kMinSectionArea_m2 = 1e-4;

/// Checks `world` against the limits above, which the world loader applies to every file and
/// the simulator to every WorldDescription it builds. Does not repeat the loader's own checks
/// (positive sizes, colours); NaN or infinite sizes fail here too.
/// @throw std::invalid_argument naming the key (as a path such as `objects[3].node_spacing_m`,
///        with the object's name), the value, and the limit it breaks.
void checkWorldLimits(const WorldDescription& world);

}  // namespace haptic_exploration::world
