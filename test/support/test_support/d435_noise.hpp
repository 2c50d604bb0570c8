#pragma once
// What a D435 does to an exact organised depth frame, for the map tests and the map benchmark:
//   - axial noise along each pixel's ray, sigma(r) = a + b r^2 with r the range, the model
//     ElevationMapParams fuses with (noise_sigma_base_m, noise_sigma_range2_per_m);
//   - stereo mismatches: a share of the pixels whose disparity is off by up to a few pixels
//     (the heavy tail real frames show on weak texture), a depth error of z^2 dd / (f B);
//   - holes: blobs of pixels without a return, and invalid pixels at depth discontinuities
//     (the left-right check fails where one camera sees what the other cannot);
//   - flying pixels at depth edges: depth between the foreground and the background.
// The defaults put about a quarter of a frame's points through ElevationMap's rejection paths
// (outlier gate and top band, IntegrationStats::points_gated): ~24% on bench/map_bench's scene.
// Input and output are organised clouds (width x height, row-major, NaN for no return), as
// synthetic::render with keep_invalid = true delivers them. Seeded: the same rng state gives the
// same frame.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "haptic_exploration/map/colored_point_cloud.hpp"

namespace haptic_exploration::synthetic {

struct D435NoiseOptions {
  double sigma_base_m = 0.001;         ///< a of sigma(r) = a + b r^2 [m] (ElevationMapParams)
  double sigma_range2_per_m = 0.005;   ///< b [1/m]
  double mismatch_fraction = 0.01;     ///< share of valid pixels with a disparity mismatch
  double mismatch_max_px = 1.75;       ///< mismatch disparity error, uniform in +-[0.5, max] px
  double focal_baseline_px_m = 16.85;  ///< f B: 337 px x 0.050 m (D435 at 640x480)
  double edge_relative_jump = 0.10;    ///< neighbours whose depths differ by more than this
                                       ///< share of the nearer one form a depth edge
  double edge_flying_fraction = 0.6;   ///< of the edge pixels: depth mixed across the edge
  double edge_hole_fraction = 0.3;     ///< of the edge pixels: no return
  int hole_blobs = 60;                 ///< blobs of missing depth per frame
  int hole_max_radius_px = 8;          ///< blob radius, uniform in [1, max] [px]
};

/// The organised cloud `exact` (width x height pixels, optical frame) as a D435 would return it.
/// @throw std::invalid_argument if exact does not hold width * height points.
inline ColoredPointCloud applyD435Noise(const ColoredPointCloud& exact, int width, int height,
                                        const D435NoiseOptions& o, std::mt19937& rng) {
  if (width <= 0 || height <= 0 ||
      exact.size() != static_cast<Eigen::Index>(width) * static_cast<Eigen::Index>(height)) {
    throw std::invalid_argument("applyD435Noise: exact must hold width * height points");
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto at = [width](int u, int v) { return static_cast<Eigen::Index>(v) * width + u; };
  const auto depth = [&](Eigen::Index i) { return exact.points(2, i); };  // NaN: no return
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);

  ColoredPointCloud out = exact;
  // Depth edges: the farther pixel of a neighbouring pair whose depths jump.
  std::vector<unsigned char> edge(static_cast<std::size_t>(exact.size()), 0);
  std::vector<float> across(static_cast<std::size_t>(exact.size()), nan);  // the nearer depth
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Index i = at(u, v);
      for (const Eigen::Index j :
           {u + 1 < width ? at(u + 1, v) : -1, v + 1 < height ? at(u, v + 1) : -1}) {
        if (j < 0) continue;
        const float zi = depth(i), zj = depth(j);
        if (!(std::isfinite(zi) && std::isfinite(zj))) continue;
        if (std::fabs(zi - zj) <= o.edge_relative_jump * std::min(zi, zj)) continue;
        const Eigen::Index far = zi > zj ? i : j;
        edge[static_cast<std::size_t>(far)] = 1;
        across[static_cast<std::size_t>(far)] = std::min(zi, zj);
      }
    }
  }
  for (Eigen::Index i = 0; i < exact.size(); ++i) {
    const float z = depth(i);
    if (!std::isfinite(z)) continue;
    double scale = 1.0;  // the point moves along its ray: p * scale
    if (edge[static_cast<std::size_t>(i)] != 0) {
      const double x = uniform(rng);
      if (x < o.edge_hole_fraction) {
        out.points.col(i).setConstant(nan);
        continue;
      }
      if (x < o.edge_hole_fraction + o.edge_flying_fraction) {
        const double near = across[static_cast<std::size_t>(i)];
        scale = (near + uniform(rng) * (z - near)) / z;
      }
    }
    if (uniform(rng) < o.mismatch_fraction) {
      const double dd =
          (0.5 + uniform(rng) * (o.mismatch_max_px - 0.5)) * (uniform(rng) < 0.5 ? -1.0 : 1.0);
      const double dz = z * z * dd / o.focal_baseline_px_m;
      scale *= std::max(0.05, (z + dz) / z);
    }
    const double r = scale * exact.points.col(i).norm();
    const double sigma = o.sigma_base_m + o.sigma_range2_per_m * r * r;
    scale *= (r + sigma * normal(rng)) / r;
    out.points.col(i) = (exact.points.col(i).cast<double>() * scale).cast<float>();
  }
  std::uniform_int_distribution<int> pick_u(0, width - 1), pick_v(0, height - 1);
  std::uniform_int_distribution<int> pick_r(1, std::max(1, o.hole_max_radius_px));
  for (int b = 0; b < o.hole_blobs; ++b) {
    const int cu = pick_u(rng), cv = pick_v(rng), rad = pick_r(rng);
    for (int v = std::max(0, cv - rad); v <= std::min(height - 1, cv + rad); ++v)
      for (int u = std::max(0, cu - rad); u <= std::min(width - 1, cu + rad); ++u)
        if ((u - cu) * (u - cu) + (v - cv) * (v - cv) <= rad * rad)
          out.points.col(at(u, v)).setConstant(nan);
  }
  return out;
}

}  // namespace haptic_exploration::synthetic
