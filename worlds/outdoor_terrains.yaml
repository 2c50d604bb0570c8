# Outdoor terrains of Section 5.3 (Fig. 14, Table 5): patches of sparse grass, dense grass with
# hay, a tree trunk and rocks on a meadow, each with its colours and the force the robot needs to
# push through it (Table 5's ground truth as the design target: sparse grass ~1.1 N, dense grass
# with hay ~2.5 N, tree trunk ~13.9 N, rocks ~12.3 N). The grass patches are compliant stalks:
# each stalk_segments segments of stalk_diameter_m on angular springs (root and joints), roots
# stalk_spacing_m apart on a jittered grid, size_m z tall; the simulator sets the spring
# stiffness from push_force_N so that the bumper reads it while the push reflex walks into the
# patch at its 0.05 m/s, from any heading (src/sim/stalks.hpp, test/sim/outdoor_push_test.cpp;
# calibrated with 0.01 m stalks, thinner ones read less): the stalks bend elastically about their
# roots under the plate's bottom edge and slip under it, so the robot walks through. The trunk
# and the rocks are rigid and stall the robot; their push_force_N is what the bumper reads when
# the robot's traction limit (about 13.7 N) is reached against them, through this experiment's
# calibration (config/calibration/outdoor_terrains.yaml, the paper's Fig. 13 cubic; Table 4's
# limit row would turn it into ~2 kN).
# A white board fence, 1 m high (above the camera, so the ground beyond is never seen), closes
# the 8 x 8 m meadow: what the robot can see and reach bounds the exploration, as the arena's
# walls do indoors.
# Format: see the header of arena_indoor.yaml.
name: outdoor_terrains
ground: {size_m: 20.0, color_rgb: [105, 90, 60]}
robot_start: {position_m: [0.0, 0.0], yaw_deg: 0.0}

objects:
  - {name: sparse_grass, kind: stalks, position_m: [2.0, 0.0, 0.0], size_m: [1.2, 1.4, 0.30],
     color_rgb: [95, 160, 60], push_force_N: 1.1, stalk_spacing_m: 0.09, stalk_diameter_m: 0.01,
     stalk_segments: 2}
  - {name: dense_grass_with_hay, kind: stalks, position_m: [0.0, 2.5, 0.0], size_m: [1.4, 1.2, 0.35],
     color_rgb: [70, 120, 40], extra_colors_rgb: [[200, 180, 100], [180, 160, 90]], push_force_N: 2.5,
     stalk_spacing_m: 0.06, stalk_diameter_m: 0.01, stalk_segments: 2}
  - {name: tree_trunk, kind: rigid, shape: cylinder, position_m: [-2.2, 0.0, 1.0],
     size_m: [0.45, 0.45, 2.0], color_rgb: [85, 65, 50], push_force_N: 13.9}
  - {name: rock_1, kind: rigid, position_m: [0.2, -2.4, 0.15], yaw_deg: 25, size_m: [0.6, 0.45, 0.3],
     color_rgb: [120, 120, 115], push_force_N: 12.3}
  - {name: rock_2, kind: rigid, position_m: [1.1, -2.9, 0.12], yaw_deg: -10, size_m: [0.4, 0.4, 0.24],
     color_rgb: [135, 132, 125], push_force_N: 12.3}
  - {name: fence_north, kind: rigid, position_m: [0.0, 4.05, 0.5], size_m: [8.2, 0.1, 1.0],
     color_rgb: &boards [215, 215, 205]}
  - {name: fence_south, kind: rigid, position_m: [0.0, -4.05, 0.5], size_m: [8.2, 0.1, 1.0],
     color_rgb: *boards}
  - {name: fence_east, kind: rigid, position_m: [4.05, 0.0, 0.5], size_m: [0.1, 8.0, 1.0],
     color_rgb: *boards}
  - {name: fence_west, kind: rigid, position_m: [-4.05, 0.0, 0.5], size_m: [0.1, 8.0, 1.0],
     color_rgb: *boards}

sections:
  - {name: meadow, boxes: [{min_m: [-4.0, -4.0], max_m: [4.0, 4.0]}]}
