#pragma once
// What a simulated world contains, as read from worlds/*.yaml (see world_loader.hpp): the
// obstacles with pose, size, colour and kind, the robot's start pose and the ground-truth floor
// sections a mission reports against (Section 5.2, Fig. 6 of the paper). Plain data, no Bullet.
//
// Frames: the world frame is z up, the floor is the plane z = 0. Units are in the member names.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "haptic_exploration/common/rgb8.hpp"

namespace haptic_exploration::world {

/// How an obstacle reacts to the robot pushing it.
enum class ObjectKind {
  kRigid,   ///< static box or cylinder (walls, wooden boxes, tree trunk, rocks): never moves
  kCloth,   ///< fabric curtain pinned along its top edge (btSoftBody patch)
  kStalks,  ///< a patch of compliant vegetation stalks, each bending about its root
};

/// Shape of a rigid object.
enum class RigidShape {
  kBox,       ///< size_m = full extents [x, y, z] in the object's frame
  kCylinder,  ///< vertical axis; size_m = [diameter, diameter, height] (x is used for the diameter)
};

/// One obstacle. The object frame is the world frame shifted to `position_m` and turned by
/// `yaw_deg` about world z.
struct WorldObject {
  std::string name;  ///< unique within the world; used in error messages
  ObjectKind kind = ObjectKind::kRigid;
  RigidShape shape = RigidShape::kBox;  ///< rigid objects only
  /// Rigid: centre of the shape. Cloth: centre of the hanging sheet (its top edge is pinned at
  /// z + height/2). Stalks: centre of the patch on the floor (z is normally 0).
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;  ///< rotation about world z, counter-clockwise seen from above
  /// Rigid box: extents [x, y, z]. Cloth: [width along object x, unused (thickness), height].
  /// Stalks: patch extents [x, y] and the stalk height z.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Rgb8 color;                      ///< main colour (sRGB)
  std::vector<Rgb8> extra_colors;  ///< stalks only: further colours mixed in (e.g. hay)
  /// Ground-truth force to push through [N] (Table 5), for reports and learning checks.
  /// Stalks: the simulator sets the stalk stiffness from it. Cloth: informative; the sheet's
  /// behaviour follows from mass_kg and the file states the mean reading measured at the shipped
  /// physics step (docs/performance.md). Rigid: informative (the robot reads whatever its
  /// traction allows). NaN when the file does not state it.
  double push_force_N = std::numeric_limits<double>::quiet_NaN();
  // ---- cloth only ----
  double mass_kg = 0.0;          ///< total mass of the sheet (about 1 kg per 1 x 0.6 m, default)
  double node_spacing_m = 0.05;  ///< distance between neighbouring cloth nodes
  // ---- stalks only ----
  double stalk_spacing_m = 0.06;   ///< mean distance between stalk roots (jittered grid)
  double stalk_diameter_m = 0.01;  ///< collision diameter of a stalk
  int stalk_segments = 2;          ///< rigid segments per stalk, joined by angular springs

  /// Whether the floor point (x, y) [m, world] lies in the object's footprint grown by
  /// margin_m: a disc for a cylinder, else the rotated x-y rectangle of size_m (a cloth sheet's
  /// is its width by 0 thickness, so it needs a margin to contain anything).
  bool footprintContains(const Eigen::Vector2d& point_m, double margin_m = 0.0) const;
};

/// A closed simple polygon on the floor, counter-clockwise or clockwise, vertices in [m].
using FloorPolygon = std::vector<Eigen::Vector2d>;

/// A ground-truth section of the arena: the floor a mission should explore there.
struct Section {
  std::string name;
  std::vector<FloorPolygon> polygons_m;  ///< non-overlapping pieces of floor

  /// Floor area of the section [m^2] (sum of the pieces; shoelace formula).
  double area_m2() const;
  /// True when the floor point (x, y) [m] lies in one of the pieces.
  bool contains(const Eigen::Vector2d& point_m) const;
};

struct WorldDescription {
  std::string name;             ///< `name` key, or the file stem
  std::string source_path;      ///< file it was loaded from (empty when built in code)
  double ground_size_m = 20.0;  ///< side of the square ground box centred at the origin
  Rgb8 ground_color{128, 128, 128};
  Eigen::Vector2d robot_start_position_m = Eigen::Vector2d::Zero();  ///< floor position
  double robot_start_yaw_deg = 0.0;
  std::vector<WorldObject> objects;
  std::vector<Section> sections;

  /// Index into `sections` of the first section containing the floor point, or -1.
  int sectionAt(const Eigen::Vector2d& point_m) const;
  /// Sum of the section areas [m^2].
  double sectionsArea_m2() const;
  /// Section floor area not covered by the footprints of rigid objects [m^2], estimated on a
  /// grid of `cell_m` cells (cell centres tested). Throws std::invalid_argument if cell_m <= 0.
  double reachableFloorArea_m2(double cell_m = 0.02) const;
  /// True when the floor point is inside the footprint of a rigid object.
  bool insideRigidFootprint(const Eigen::Vector2d& point_m) const;
};

}  // namespace haptic_exploration::world
