#pragma once
// Private to src/map: the free-space carving state of ElevationMap (an OctoMap ColorOcTree and
// its reused scratch buffers). Only the map's own .cpp files include it, so OctoMap stays out of
// the public header.

#include <octomap/ColorOcTree.h>

#include <utility>
#include <vector>

#include "haptic_exploration/map/elevation_map.hpp"

namespace haptic_exploration {

struct ElevationMap::Carver {
  explicit Carver(double resolution) : tree(resolution) {
    // OctoMap's default sensor model (hit 0.7, miss 0.4, clamping 0.12..0.97): a voxel seen
    // occupied needs a few free passes before it flips, so one grazing ray does not carve a top.
  }
  // OctoMap trees are copy-constructible but not assignable; the scratch buffers start empty.
  Carver(const Carver& other) : tree(other.tree) {}
  Carver& operator=(const Carver&) = delete;
  octomap::ColorOcTree tree;
  octomap::Pointcloud scan;  // reused buffers: no allocation per cloud once warm
  std::vector<Rgb8> scan_colors;
  octomap::KeySet free_cells;
  octomap::KeySet occupied_cells;
  std::vector<std::pair<CellIndex, float>> lowered;  // cell, new height
};

}  // namespace haptic_exploration
