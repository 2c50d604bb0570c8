#pragma once
// What rviz and remote consumers see of the map: the mirrors of the geometric map (mapper), the
// haptic map (fuser) and the predictions (learner), fused by eq. (4) into traversability and
// published as one PointCloud2 with a field per layer and an OccupancyGrid.

#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/PointCloud2.h>

#include "map_tiles.hpp"

namespace haptic_exploration::nodes {

class MapView {
 public:
  /// f_trav_n: F_trav of eq. (2) (Table 3: 2 N), applied to fused and predicted forces.
  explicit MapView(double f_trav_n = 2.0) : f_trav_n_(f_trav_n) {}
  void setTraversableForce(double f_trav_n) { f_trav_n_ = f_trav_n; }

  TileMirror geometry;    ///< elevation_m, variance_m2, rgb, p_geom
  TileMirror haptic;      ///< haptic_force_n, haptic_variance_n2
  TileMirror prediction;  ///< predicted_force_n, entropy_nat

  /// eq. (4) at c: NaN for an unobserved cell, else 0 or 1 (p_haptic, else p_predict for an
  /// apparent obstacle, else 1). A geometry tile that carries its own traversability (the
  /// explorer's, with the Sec. 4.5 clearance) is taken as it is.
  float traversability(CellIndex c) const;

  /// One point per observed cell at (centre x, centre y, elevation) in header.frame_id, fields
  /// x y z rgb elevation p_geom traversability predicted_force_n entropy_nat haptic_force_n
  /// (float32; NaN where a layer has no value).
  sensor_msgs::PointCloud2 toCloud(const std_msgs::Header& header) const;

  /// Traversability over the geometry's bounds as an OccupancyGrid (0 free, 100 obstacle, -1
  /// unknown); an empty 0 x 0 grid before the first tile.
  nav_msgs::OccupancyGrid toOccupancyGrid(const std_msgs::Header& header) const;

  void clear() {
    geometry.clear();
    haptic.clear();
    prediction.clear();
  }

 private:
  float layerValue(CellIndex c, TileFloatLayer layer, const TileMirror& fallback) const;
  double f_trav_n_;
};

}  // namespace haptic_exploration::nodes
