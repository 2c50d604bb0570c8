# The paper's indoor escape arena (Section 5.2, Fig. 6), about 34 m^2 of floor in three sections
# that cannot see each other: an office room (section 1, the start) whose only exit is a purple
# fabric curtain into a corridor, which a second purple curtain splits into sections 2 and 3.
#
# Format (read by haptic_exploration::world::loadWorld; unknown keys are errors):
#   name: string                     world name (defaults to the file stem)
#   ground: {size_m, color_rgb}      square ground box centred at the origin, top face at z = 0
#   robot_start: {position_m: [x, y], yaw_deg}
#   objects: list of
#     name: unique string
#     kind: rigid | cloth | stalks
#     position_m: [x, y, z]          rigid: shape centre; cloth: sheet centre; stalks: patch centre
#     yaw_deg: rotation about z (default 0)
#     size_m: [x, y, z]              rigid box extents / cylinder [diameter, diameter, height];
#                                    cloth [width, unused, height] in its local x-z plane;
#                                    stalks [patch x, patch y, stalk height]
#     color_rgb: [r, g, b]           0..255
#     push_force_N: force to push through [N] (stalks: sets their stiffness; cloth: the measured
#                   mean reading at the shipped step; rigid: informative)
#     rigid:  shape: box | cylinder (default box)
#     cloth:  mass_kg (required), node_spacing_m (default 0.05); pinned along its top edge
#     stalks: extra_colors_rgb: [[r,g,b], ...], stalk_spacing_m, stalk_diameter_m, stalk_segments
#   sections: list of {name, boxes: [{min_m: [x, y], max_m: [x, y]}], polygons: [[[x, y], ...]]}
#             ground-truth floor regions a mission reports against
name: arena_indoor
ground: {size_m: 20.0, color_rgb: [150, 150, 145]}
robot_start: {position_m: [-6.0, 0.0], yaw_deg: 0.0}


objects:
  # ---- section 1: office room, x in [-7, -3], y in [-1.75, 1.75]; walls 1 m high, white ----
  - {name: room_wall_west, kind: rigid, position_m: [-7.050, 0.000, 0.500], size_m: [0.100, 3.700, 1.000], color_rgb: &white [235, 235, 230]}
  - {name: room_wall_north, kind: rigid, position_m: [-5.000, 1.800, 0.500], size_m: [4.200, 0.100, 1.000], color_rgb: *white}
  - {name: room_wall_south, kind: rigid, position_m: [-5.000, -1.800, 0.500], size_m: [4.200, 0.100, 1.000], color_rgb: *white}
  - {name: room_wall_east_north, kind: rigid, position_m: [-2.950, 1.125, 0.500], size_m: [0.100, 1.250, 1.000], color_rgb: *white}
  - {name: room_wall_east_south, kind: rigid, position_m: [-2.950, -1.125, 0.500], size_m: [0.100, 1.250, 1.000], color_rgb: *white}
  # rigid brown wooden boxes
  - {name: room_box_1, kind: rigid, position_m: [-5.5, 1.0, 0.2], size_m: [0.6, 0.4, 0.4], color_rgb: &wood [140, 95, 55]}
  - {name: room_box_2, kind: rigid, position_m: [-4.6, -1.1, 0.2], yaw_deg: 20, size_m: [0.5, 0.5, 0.4], color_rgb: *wood}
  - {name: room_box_3, kind: rigid, position_m: [-3.9, 1.2, 0.15], size_m: [0.4, 0.6, 0.3], color_rgb: *wood}
  # the only way out: a purple fabric curtain in the east doorway (1.0 m wide, 0.64 m high: the
  # 0.4 m robot keeps 0.2 m from each door post, so a narrower door leaves it no room)
  - {name: curtain_room_exit, kind: cloth, position_m: [-2.95, 0.0, 0.33], yaw_deg: 90, size_m: [0.96, 0.0, 0.60], color_rgb: &purple [110, 40, 140], mass_kg: 0.95, push_force_N: 1.0}

  # ---- corridor, y in [-1, 1]: section 2 x in [-2.9, 1.95], section 3 x in [2.05, 7] ----
  - {name: corridor_wall_north, kind: rigid, position_m: [2.100, 1.050, 0.500], size_m: [10.000, 0.100, 1.000], color_rgb: *white}
  - {name: corridor_wall_south, kind: rigid, position_m: [2.100, -1.050, 0.500], size_m: [10.000, 0.100, 1.000], color_rgb: *white}
  - {name: corridor_wall_east, kind: rigid, position_m: [7.050, 0.000, 0.500], size_m: [0.100, 2.000, 1.000], color_rgb: *white}
  - {name: section2_box_1, kind: rigid, position_m: [-1.2, 0.6, 0.2], size_m: [0.5, 0.5, 0.4], color_rgb: *wood}
  - {name: section2_box_2, kind: rigid, position_m: [0.6, -0.65, 0.2], yaw_deg: -15, size_m: [0.6, 0.4, 0.4], color_rgb: *wood}
  # the divider between sections 2 and 3, its doorway closed by the second purple curtain
  - {name: divider_north, kind: rigid, position_m: [2.000, 0.750, 0.500], size_m: [0.100, 0.500, 1.000], color_rgb: *white}
  - {name: divider_south, kind: rigid, position_m: [2.000, -0.750, 0.500], size_m: [0.100, 0.500, 1.000], color_rgb: *white}
  - {name: curtain_divider, kind: cloth, position_m: [2.0, 0.0, 0.33], yaw_deg: 90, size_m: [0.96, 0.0, 0.60], color_rgb: *purple, mass_kg: 0.95, push_force_N: 1.0}
  - {name: section3_box_1, kind: rigid, position_m: [3.8, 0.55, 0.2], size_m: [0.6, 0.6, 0.4], color_rgb: *wood}
  - {name: section3_box_2, kind: rigid, position_m: [5.6, -0.5, 0.15], yaw_deg: 30, size_m: [0.4, 0.5, 0.3], color_rgb: *wood}

sections:
  - {name: section_1_office, boxes: [{min_m: [-7.0, -1.75], max_m: [-3.0, 1.75]}]}
  - {name: section_2_corridor, boxes: [{min_m: [-2.9, -1.0], max_m: [1.95, 1.0]}]}
  - {name: section_3_corridor, boxes: [{min_m: [2.05, -1.0], max_m: [7.0, 1.0]}]}
