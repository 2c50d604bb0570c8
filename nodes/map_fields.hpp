#pragma once
// Field lists of the map module's config structs (YAML keys of config/elevation_mapper.yaml).

#include "haptic_exploration/map/elevation_map.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"
#include "parameters.hpp"

namespace haptic_exploration {

template <class V>
void visitFields(V& v, ElevationMapParams& p) {
  v("cell_size_m", p.cell_size_m);
  v("min_range_m", p.min_range_m);
  v("max_range_m", p.max_range_m);
  v("noise_sigma_base_m", p.noise_sigma_base_m);
  v("noise_sigma_range2_per_m", p.noise_sigma_range2_per_m);
  v("min_variance_m2", p.min_variance_m2);
  v("outlier_gate_sigmas", p.outlier_gate_sigmas);
  v("rejection_variance_growth", p.rejection_variance_growth);
  v("top_band_sigmas", p.top_band_sigmas);
  v("color_min_weight", p.color_min_weight);
  v("carving_enabled", p.carving_enabled);
  v("carving_every_n_clouds", p.carving_every_n_clouds);
  v("carving_resolution_m", p.carving_resolution_m);
  v("carving_ray_stride", p.carving_ray_stride);
  v("carving_margin_m", p.carving_margin_m);
}

template <class V>
void visitFields(V& v, GeometricTraversabilityParams& p) {
  v("max_step_height_m", p.max_step_height_m);
  v.enumeration("unknown_neighbours", p.unknown_neighbours,
                {{"ignore", UnknownNeighbourPolicy::kIgnore},
                 {"obstacle", UnknownNeighbourPolicy::kObstacle}});
}

}  // namespace haptic_exploration
