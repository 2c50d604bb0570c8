// DepthEdgeFilter on hand-made depth images: planes stay whole at any slope, edges lose their
// rims, flying pixels and mismatches go.

#include "haptic_exploration/map/depth_edge_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace haptic_exploration {
namespace {

constexpr int kW = 16, kH = 12;

CameraIntrinsics camera() {
  CameraIntrinsics k;
  k.width = kW;
  k.height = kH;
  k.fx = k.fy = 20.0;
  k.cx = 7.5;
  k.cy = 5.5;
  return k;
}

// Exact depths of a plane whose inverse depth is w = w0 + gu u + gv v (every plane is one).
std::vector<float> plane(double w0, double gu, double gv) {
  std::vector<float> depth(kW * kH);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u)
      depth[v * kW + u] = static_cast<float>(1.0 / (w0 + gu * u + gv * v));
  }
  return depth;
}

std::vector<int> removedPixels(const std::vector<float>& before, const std::vector<float>& after) {
  std::vector<int> out;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before[i] > 0.0f && after[i] == 0.0f) out.push_back(static_cast<int>(i));
  }
  return out;
}

TEST(DepthEdgeFilter, APlaneLosesNothingAtAnySlope) {
  DepthEdgeFilter filter{ElevationMapParams{}};
  // Face on at 2 m; a floor at a grazing angle, its inverse depth falling 0.03 /m per row (a
  // step of 6 % of the depth at 2 m, far above the noise); steep in both directions.
  for (const auto& g : {std::vector<double>{0.5, 0.0, 0.0}, std::vector<double>{0.25, 0.0, 0.03},
                        std::vector<double>{0.9, 0.02, 0.05}}) {
    std::vector<float> depth = plane(g[0], g[1], g[2]);
    EXPECT_EQ(filter.apply(depth, camera()), 0u) << g[0] << " " << g[1] << " " << g[2];
  }
}

TEST(DepthEdgeFilter, AStepEdgeLosesTwoPixelsOnEitherSide) {
  // Columns 0-7 a face at 1 m, columns 8-15 a wall at 2 m behind it.
  std::vector<float> depth(kW * kH);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) depth[v * kW + u] = u < 8 ? 1.0f : 2.0f;
  }
  const std::vector<float> before = depth;
  DepthEdgeFilter filter{ElevationMapParams{}};
  // The rims (columns 7 and 8) bend; the ring takes columns 6 and 9.
  EXPECT_EQ(filter.apply(depth, camera()), static_cast<std::size_t>(4 * kH));
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      EXPECT_EQ(depth[v * kW + u] == 0.0f, u >= 6 && u <= 9) << u << "," << v;
    }
  }
}

TEST(DepthEdgeFilter, FlyingPixelsBetweenForegroundAndBackgroundGo) {
  // A column of flying pixels halfway (in inverse depth, where a stereo matcher puts them)
  // between the face at 1 m and the wall at 2 m: collinear with both, so no bend at them.
  std::vector<float> depth(kW * kH);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) depth[v * kW + u] = u < 7 ? 1.0f : (u == 7 ? 1.0f / 0.75f : 2.0f);
  }
  DepthEdgeFilter filter{ElevationMapParams{}};
  filter.apply(depth, camera());
  // The flying pixel (7) is the far side of the bend at the face's rim (6); both rims (6, 8)
  // bend; the ring takes 5 and 9.
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      EXPECT_EQ(depth[v * kW + u] == 0.0f, u >= 5 && u <= 9) << u << "," << v;
    }
  }
}

TEST(DepthEdgeFilter, AFlyingPixelNearTheForegroundGoesWithTheRing) {
  // A box side at 1.75 m before a wall at 2 m, a flying pixel at 1.8 m between them: its step
  // to the box (0.016 /m) and its own bend (0.04 /m) are within the bound at 2 m (4 sqrt(6)
  // sigma_w = 0.051 /m), but the wall pixel behind it bends by 0.055 /m.
  std::vector<float> depth(kW * kH);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) depth[v * kW + u] = u < 7 ? 1.75f : (u == 7 ? 1.8f : 2.0f);
  }
  ElevationMapParams p;
  DepthEdgeFilter filter{p};
  filter.apply(depth, camera());
  for (int v = 0; v < kH; ++v) {
    EXPECT_EQ(depth[v * kW + 7], 0.0f) << "flying pixel, row " << v;
    EXPECT_EQ(depth[v * kW + 8], 0.0f) << "the wall's rim, row " << v;
    EXPECT_EQ(depth[v * kW + 5], 1.75f) << "the box, row " << v;
    EXPECT_EQ(depth[v * kW + 10], 2.0f) << "the wall, row " << v;
  }
}

TEST(DepthEdgeFilter, AMismatchGoesAndItsSurfaceStays) {
  // A wall at 2 m with one pixel whose disparity is 1 px off at f B = 16.85 px m: w + 0.059 /m,
  // 0.22 m nearer. Its neighbours bend too (the test is symmetric) and the ring takes the next
  // ones; farther pixels stay.
  std::vector<float> depth = plane(0.5, 0.0, 0.0);
  const int i = 5 * kW + 6;
  depth[i] = 1.0f / (0.5f + 1.0f / 16.85f);
  const std::vector<float> before = depth;
  DepthEdgeFilter filter{ElevationMapParams{}};
  filter.apply(depth, camera());
  const std::vector<int> removed = removedPixels(before, depth);
  EXPECT_EQ(depth[i], 0.0f);
  for (int j : removed) {
    EXPECT_LE(std::abs(j % kW - 6) + std::abs(j / kW - 5), 2) << "pixel " << j;
  }
  EXPECT_EQ(removed.size(), 13u);  // the pixel, 4 neighbours that bend, 8 in the ring
}

TEST(DepthEdgeFilter, NoiseWithinTheModelStays) {
  // The map's model at 2 m: sigma(r) = 0.001 + 0.005 r^2 = 21 mm; +-1 sigma alternating (a
  // bend of 4 sigma_w against a bound of 4 x sqrt(6) sigma_w) keeps every pixel.
  std::vector<float> depth = plane(0.5, 0.0, 0.0);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) depth[v * kW + u] += ((u + v) % 2 == 0 ? 1.0f : -1.0f) * 0.018f;
  }
  DepthEdgeFilter filter{ElevationMapParams{}};
  EXPECT_EQ(filter.apply(depth, camera()), 0u);
}

TEST(DepthEdgeFilter, ASpeckleInAHoleGoes) {
  std::vector<float> depth(kW * kH, 0.0f);
  depth[4 * kW + 4] = 1.5f;  // alone
  depth[8 * kW + 8] = 1.5f;  // two that agree: kept
  depth[8 * kW + 9] = 1.5f;
  DepthEdgeFilter filter{ElevationMapParams{}};
  EXPECT_EQ(filter.apply(depth, camera()), 1u);
  EXPECT_EQ(depth[4 * kW + 4], 0.0f);
  EXPECT_EQ(depth[8 * kW + 8], 1.5f);
}

TEST(DepthEdgeFilter, TheOrganisedCloudLosesTheSamePixelsAsTheDepthImage) {
  std::vector<float> depth(kW * kH);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) depth[v * kW + u] = u < 7 ? 1.0f : (u == 7 ? 1.3f : 2.0f);
  }
  depth[3 * kW + 12] = 1.8f;  // a mismatch on the wall
  depth[10 * kW + 2] = 0.0f;  // a hole
  const CameraIntrinsics k = camera();
  ColoredPointCloud cloud;
  cloud.resize(kW * kH);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const float z = depth[v * kW + u];
      const float nan = std::numeric_limits<float>::quiet_NaN();
      cloud.points.col(v * kW + u) =
          z > 0.0f ? Eigen::Vector3f((u - 7.5f) * z / 20.0f, (v - 5.5f) * z / 20.0f, z)
                   : Eigen::Vector3f(nan, nan, nan);
    }
  }
  DepthEdgeFilter filter{ElevationMapParams{}};
  const std::size_t from_image = filter.apply(depth, k);
  EXPECT_GT(from_image, 0u);
  EXPECT_EQ(filter.apply(cloud, kW, kH), from_image);
  for (int i = 0; i < kW * kH; ++i) {
    EXPECT_EQ(depth[i] == 0.0f, std::isnan(cloud.points(2, i))) << "pixel " << i;
  }
}

TEST(DepthEdgeFilter, ZeroSigmasDisablesAndBadInputIsNamed) {
  ElevationMapParams p;
  p.depth_edge_sigmas = 0.0;
  DepthEdgeFilter off{p};
  std::vector<float> depth(kW * kH, 1.0f);
  depth[5] = 0.3f;
  EXPECT_EQ(off.apply(depth, camera()), 0u);
  EXPECT_EQ(depth[5], 0.3f);

  p.depth_edge_sigmas = std::numeric_limits<double>::quiet_NaN();
  try {
    DepthEdgeFilter bad{p};
    FAIL() << "NaN depth_edge_sigmas accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth_edge_sigmas"), std::string::npos) << e.what();
  }
  DepthEdgeFilter on{ElevationMapParams{}};
  std::vector<float> short_image(kW * kH - 1, 1.0f);
  EXPECT_THROW(on.apply(short_image, camera()), std::invalid_argument);
  ColoredPointCloud cloud;
  cloud.resize(10);
  EXPECT_THROW(on.apply(cloud, kW, kH), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
