// DepthEdgeFilter on the simulated camera's D435 model (test_support/d435_noise.hpp): what the
// filter takes out of noisy frames, and what that leaves of the phantom obstacles in the map.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "haptic_exploration/map/depth_edge_filter.hpp"
#include "haptic_exploration/map/elevation_map.hpp"
#include "test_support/d435_noise.hpp"
#include "test_support/synthetic_scene.hpp"

namespace haptic_exploration {
namespace {

// A box and a wall on a floor, seen as the hexapod sees them: 0.25 m up, pitched down 15 deg,
// the simulated camera's 320 x 240 at 87 deg.
synthetic::Scene boxAndWall() {
  synthetic::Scene s;
  s.boxes.push_back({{1.5, -0.4, 0.0}, {1.9, 0.4, 0.5}, {120, 60, 40}});
  s.boxes.push_back({{3.5, -3.0, 0.0}, {3.6, 3.0, 1.2}, {90, 90, 160}});
  return s;
}

struct Counts {
  int outliers =
      0;  // valid points off their exact surface by more than 5 sigma(r) of the map's model
  int inliers = 0;
};

Counts classify(const ColoredPointCloud& exact, const ColoredPointCloud& noisy) {
  const ElevationMapParams p;
  Counts c;
  for (Eigen::Index i = 0; i < noisy.size(); ++i) {
    const Eigen::Vector3f q = noisy.points.col(i);
    const Eigen::Vector3f e = exact.points.col(i);
    if (!q.allFinite() || !e.allFinite()) continue;
    const float r = e.norm();
    const float sigma =
        static_cast<float>(p.noise_sigma_base_m + p.noise_sigma_range2_per_m * r * r);
    ((q - e).norm() > 5.0f * sigma ? c.outliers : c.inliers)++;
  }
  return c;
}

TEST(DepthEdgeFilterNoise, RemovesFlyingPixelsAndMismatchesAndKeepsTheSurfaces) {
  const CameraIntrinsics k = synthetic::intrinsics(320, 240, 87.0);
  const Eigen::Isometry3d T = synthetic::cameraPose({0.0, 0.0, 0.25}, 0.0, 15.0 * M_PI / 180.0);
  synthetic::RenderOptions o;
  o.keep_invalid = true;
  const ColoredPointCloud exact = synthetic::render(boxAndWall(), T, k, o);
  std::mt19937 rng(7);
  DepthEdgeFilter filter{ElevationMapParams{}};
  Counts before_total, after_total;
  for (int frame = 0; frame < 5; ++frame) {
    ColoredPointCloud noisy =
        synthetic::applyD435Noise(exact, k.width, k.height, synthetic::D435NoiseOptions{}, rng);
    const Counts before = classify(exact, noisy);
    filter.apply(noisy, k.width, k.height);
    const Counts after = classify(exact, noisy);
    before_total.outliers += before.outliers;
    before_total.inliers += before.inliers;
    after_total.outliers += after.outliers;
    after_total.inliers += after.inliers;
  }
  // Measured over the 5 frames: 3210 outliers (0.95 % of the points) -> 31; 10.0 % of the
  // inliers go (about two pixels on either side of each edge, a ring around each mismatch).
  EXPECT_LE(after_total.outliers, before_total.outliers / 20);
  EXPECT_GE(after_total.inliers, 0.88 * before_total.inliers);
}

}  // namespace
}  // namespace haptic_exploration
