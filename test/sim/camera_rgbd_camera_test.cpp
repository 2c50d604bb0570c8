// The simulated D435-like RGB-D camera: analytic depth of planes, noise statistics, colours,
// near-plane clipping, back-projection, range limits, parameter validation and determinism.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/sim/rgbd_camera.hpp"

namespace haptic_exploration::sim {
namespace {

ColoredMesh quadMesh(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                     const Eigen::Vector3f& d, Rgb8 color) {
  ColoredMesh m;
  m.vertices_world.resize(3, 4);
  m.vertices_world << a, b, c, d;
  m.triangles = {0, 1, 2, 0, 2, 3};
  m.triangle_colors = {color, color};
  return m;
}

// Axis-aligned box, 12 triangles wound counter-clockwise seen from outside.
ColoredMesh boxMesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, Rgb8 color) {
  ColoredMesh m;
  m.vertices_world.resize(3, 8);
  for (int i = 0; i < 8; ++i) {
    m.vertices_world.col(i) = Eigen::Vector3f((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                                              (i & 4) ? hi.z() : lo.z());
  }
  m.triangles = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  m.triangle_colors.assign(12, color);
  return m;
}

// A wall facing the camera at z = distance in the optical frame, much larger than the view.
ColoredMesh frontWall(float distance, Rgb8 color) {
  const float s = 10.0f * distance;
  return quadMesh({-s, -s, distance}, {s, -s, distance}, {s, s, distance}, {-s, s, distance},
                  color);
}

RgbdCameraParams noiseless() {
  RgbdCameraParams p;
  p.noise.enabled = false;
  p.lighting_enabled = false;
  return p;
}

// The D435 mounting used in the tests: optical frame of a camera at `position` looking along
// world +x, with world z up (optical z = world x, optical x = -world y, optical y = -world z).
Eigen::Isometry3d forwardCamera(const Eigen::Vector3d& position) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1,  //
      -1, 0, 0,           //
      0, -1, 0;
  T.translation() = position;
  return T;
}

std::size_t pixel(const CameraIntrinsics& k, int u, int v) {
  return static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
         static_cast<std::size_t>(u);
}

TEST(RgbdCamera, IntrinsicsFollowTheFieldOfView) {
  RgbdCamera camera;
  const CameraIntrinsics& k = camera.intrinsics();
  EXPECT_EQ(k.width, 320);
  EXPECT_EQ(k.height, 240);
  EXPECT_NEAR(k.fx, 160.0 / std::tan(43.5 * M_PI / 180.0), 1e-9);  // 168.6 px
  EXPECT_NEAR(k.fy, 120.0 / std::tan(29.0 * M_PI / 180.0), 1e-9);  // 216.5 px
  EXPECT_DOUBLE_EQ(k.cx, 159.5);
  EXPECT_DOUBLE_EQ(k.cy, 119.5);
  EXPECT_DOUBLE_EQ(camera.period_s(), 0.2);
}

TEST(RgbdCamera, PlaneAtKnownDistanceGivesItsDistanceAsDepthEverywhere) {
  RgbdCamera camera(noiseless());
  const RgbdFrame frame =
      camera.render({frontWall(2.0f, Rgb8{200, 200, 200})}, Eigen::Isometry3d::Identity(), 1.25);
  EXPECT_DOUBLE_EQ(frame.stamp_s, 1.25);
  ASSERT_EQ(frame.depth_m.size(), 320u * 240u);
  ASSERT_EQ(frame.color.size(), 320u * 240u);
  for (const float d : frame.depth_m) ASSERT_NEAR(d, 2.0f, 1e-3f);  // z, not range along the ray
  EXPECT_EQ(frame.cloud_optical.size(), 320 * 240);
}

struct PlaneCase {
  int width;
  int height;
  float distance_m;
};

class RgbdCameraPlaneSweep : public ::testing::TestWithParam<PlaneCase> {};

TEST_P(RgbdCameraPlaneSweep, FrontoParallelPlaneDepthAndCloudAreAnalytic) {
  const PlaneCase c = GetParam();
  RgbdCameraParams params = noiseless();
  params.width = c.width;
  params.height = c.height;
  RgbdCamera camera(params);
  const RgbdFrame frame =
      camera.render({frontWall(c.distance_m, Rgb8{3, 4, 5})}, Eigen::Isometry3d::Identity(), 0.0);
  const CameraIntrinsics& k = frame.intrinsics;
  ASSERT_EQ(frame.cloud_optical.size(), c.width * c.height);
  for (const float d : frame.depth_m) ASSERT_NEAR(d, c.distance_m, 1e-3f);
  // The outermost pixel centres sit half a pixel inside the field of view's edges.
  const Eigen::Vector3f first = frame.cloud_optical.points.col(0);
  const Eigen::Vector3f last = frame.cloud_optical.points.col(c.width * c.height - 1);
  const double half_px_x = 0.5 / k.fx, half_px_y = 0.5 / k.fy;
  EXPECT_NEAR(-first.x() / first.z(), std::tan(43.5 * M_PI / 180.0) - half_px_x, 1e-5);
  EXPECT_NEAR(-first.y() / first.z(), std::tan(29.0 * M_PI / 180.0) - half_px_y, 1e-5);
  EXPECT_NEAR(last.x() / last.z(), std::tan(43.5 * M_PI / 180.0) - half_px_x, 1e-5);
  EXPECT_NEAR(last.y() / last.z(), std::tan(29.0 * M_PI / 180.0) - half_px_y, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(ResolutionsAndDistances, RgbdCameraPlaneSweep,
                         ::testing::Values(PlaneCase{320, 240, 0.5f}, PlaneCase{320, 240, 3.9f},
                                           PlaneCase{640, 480, 1.7f}, PlaneCase{641, 479, 2.3f},
                                           PlaneCase{64, 48, 0.21f}));

TEST(RgbdCamera, CameraPoseInTheWorldIsRespected) {
  RgbdCamera camera(noiseless());
  // A wall 3 m ahead of a camera at (1, 2, 0.3) looking along world +x, and a red box above the
  // optical axis (world +z = image up) to its left (world +y = image left).
  const std::vector<ColoredMesh> scene = {
      quadMesh({4.f, -20.f, -20.f}, {4.f, 20.f, -20.f}, {4.f, 20.f, 20.f}, {4.f, -20.f, 20.f},
               Rgb8{255, 255, 255}),
      boxMesh({3.5f, 2.4f, 0.6f}, {3.9f, 2.8f, 1.0f}, Rgb8{255, 0, 0})};
  const Eigen::Isometry3d T_world_optical = forwardCamera({1.0, 2.0, 0.3});
  const RgbdFrame frame = camera.render(scene, T_world_optical, 0.0);
  const CameraIntrinsics& k = frame.intrinsics;
  EXPECT_NEAR(frame.depth_m[pixel(k, 160, 120)], 3.0f, 1e-3f);
  // Box centre (3.7, 2.6, 0.8) -> optical (-0.6, -0.5, 2.7): left of and above the centre.
  const int u = static_cast<int>(std::lround(k.cx + k.fx * -0.6 / 2.7));
  const int v = static_cast<int>(std::lround(k.cy + k.fy * -0.5 / 2.7));
  EXPECT_EQ(frame.color[pixel(k, u, v)], (Rgb8{255, 0, 0}));
  EXPECT_NEAR(frame.depth_m[pixel(k, u, v)], 2.5f, 1e-3f);  // front face at world x = 3.5
  EXPECT_TRUE(frame.T_world_optical.isApprox(T_world_optical));
}

// The range error of each valid pixel of a noisy frame of the wall z = distance over its own
// sigma(r) = a + b r^2 (r the exact range of the pixel): N(0, 1) for the axial noise.
std::vector<double> normalisedRangeErrors(const RgbdFrame& frame, const D435NoiseParams& noise,
                                          float distance) {
  const std::vector<float> ratio = D435Noise::rangePerDepth(frame.intrinsics);
  std::vector<double> errors;
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i) {
    if (frame.depth_m[i] == 0.0f) continue;
    const double r = static_cast<double>(distance) * ratio[i];
    const double sigma = noise.sigma_base_m + noise.sigma_range2_per_m * r * r;
    errors.push_back((static_cast<double>(frame.depth_m[i]) - distance) * ratio[i] / sigma);
  }
  return errors;
}

TEST(RgbdCamera, AxialNoiseIsUnbiasedWithSigmaAPlusBRangeSquared) {
  // The axial noise alone: no mismatch, edge or hole.
  RgbdCameraParams params;
  params.lighting_enabled = false;
  params.noise.mismatch_fraction = 0.0;
  params.noise.hole_blobs = 0;
  RgbdCamera camera(params);
  for (const float z : {0.5f, 2.0f, 3.5f}) {
    const RgbdFrame frame =
        camera.render({frontWall(z, Rgb8{200, 200, 200})}, Eigen::Isometry3d::Identity(), 0.0);
    const std::vector<double> e = normalisedRangeErrors(frame, params.noise, z);
    ASSERT_EQ(e.size(), frame.depth_m.size()) << "z = " << z;  // every pixel returns
    double sum = 0.0, sum_sq = 0.0, worst = 0.0;
    for (const double x : e) {
      sum += x;
      sum_sq += x * x;
      worst = std::max(worst, std::abs(x));
    }
    const double n = static_cast<double>(e.size());
    EXPECT_LT(std::abs(sum / n), 5.0 / std::sqrt(n)) << "z = " << z;  // unbiased
    EXPECT_NEAR(std::sqrt(sum_sq / n), 1.0, 0.02) << "z = " << z;
    EXPECT_LT(worst, 6.0) << "z = " << z;
    // The cloud carries the noisy depth along each pixel's ray.
    ASSERT_EQ(frame.cloud_optical.size(), static_cast<Eigen::Index>(n));
    EXPECT_FLOAT_EQ(frame.cloud_optical.points(2, 0), frame.depth_m[0]);
  }
}

TEST(RgbdCamera, DefaultNoiseOnAWallHasItsSigmaAndAFewHoles) {
  // Everything on, as in a mission: the bulk of the error (median absolute deviation, robust to
  // the mismatches' tail) follows a + b r^2 (the form ElevationMapParams fuses with); the holes
  // cost ~1.6%.
  RgbdCameraParams params;
  params.lighting_enabled = false;
  RgbdCamera camera(params);
  for (const float z : {1.0f, 3.0f}) {
    const RgbdFrame frame =
        camera.render({frontWall(z, Rgb8{200, 200, 200})}, Eigen::Isometry3d::Identity(), 0.0);
    std::vector<double> e = normalisedRangeErrors(frame, params.noise, z);
    for (double& x : e) x = std::abs(x);
    std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
    EXPECT_NEAR(1.4826 * e[e.size() / 2], 1.0, 0.05) << "z = " << z;
    const double invalid = 1.0 - static_cast<double>(e.size()) / frame.depth_m.size();
    EXPECT_GT(invalid, 0.002) << "z = " << z;
    EXPECT_LT(invalid, 0.05) << "z = " << z;
    EXPECT_EQ(frame.cloud_optical.size(), static_cast<Eigen::Index>(e.size())) << "z = " << z;
  }
}

TEST(RgbdCamera, PixelsAtADepthDiscontinuityAreInvalidOrBetweenForegroundAndBackground) {
  // A box face at z = 1.5 m in front of a wall at z = 2.5 m. An edge pixel is a wall pixel next
  // to a box pixel (the farther of a jumping pair): 30% give no return, 60% fly anywhere between
  // the two depths, the rest keep the wall's.
  const float fg = 1.5f, bg = 2.5f;
  const std::vector<ColoredMesh> scene = {
      frontWall(bg, Rgb8{200, 200, 200}),
      boxMesh({-0.5f, -0.4f, fg}, {0.5f, 0.4f, 2.0f}, Rgb8{180, 180, 180})};
  RgbdCameraParams params = noiseless();
  const RgbdFrame exact = RgbdCamera(params).render(scene, Eigen::Isometry3d::Identity(), 0.0);
  params.noise.enabled = true;
  params.noise.hole_blobs = 0;
  params.noise.mismatch_fraction = 0.0;
  params.noise.edge_flying_fraction = 0.6;
  params.noise.edge_hole_fraction = 0.3;
  const RgbdFrame noisy = RgbdCamera(params).render(scene, Eigen::Isometry3d::Identity(), 0.0);
  const CameraIntrinsics& k = exact.intrinsics;
  const auto sigma = [&](float z) {  // 4: r^2 < 4 z^2 in the image corners
    return static_cast<float>(params.noise.sigma_base_m +
                              params.noise.sigma_range2_per_m * 4 * z * z);
  };
  const float sigma_fg = sigma(fg), sigma_bg = sigma(bg);
  std::size_t edge = 0, invalid = 0, between = 0, elsewhere_invalid = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = pixel(k, u, v);
      bool at_edge = false;
      for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nu = u + du, nv = v + dv;
        if (nu < 0 || nv < 0 || nu >= k.width || nv >= k.height) continue;
        at_edge |= exact.depth_m[i] > 2.4f && exact.depth_m[pixel(k, nu, nv)] < 1.6f;
      }
      const float d = noisy.depth_m[i];
      if (!at_edge) {
        elsewhere_invalid += d == 0.0f ? 1 : 0;
        continue;
      }
      ++edge;
      if (d == 0.0f) {
        ++invalid;
        continue;
      }
      ASSERT_GE(d, fg - 5.0f * sigma_fg) << u << ", " << v;
      ASSERT_LE(d, bg + 5.0f * sigma_bg) << u << ", " << v;
      between += d > fg + 0.1f && d < bg - 0.2f ? 1 : 0;  // clear of both surfaces' noise
    }
  }
  ASSERT_GT(edge, 300u);  // the box's outline, ~4 x 90 px
  EXPECT_EQ(elsewhere_invalid, 0u);
  EXPECT_NEAR(static_cast<double>(invalid) / edge, 0.3, 0.07);
  EXPECT_GT(static_cast<double>(between) / edge, 0.25);
  // Invalid pixels are no point in the cloud.
  std::size_t valid = 0;
  for (const float d : noisy.depth_m) valid += d > 0.0f ? 1 : 0;
  EXPECT_EQ(noisy.cloud_optical.size(), static_cast<Eigen::Index>(valid));
}

TEST(RgbdCamera, ADarkSurfaceGivesMostlyNoReturn) {
  RgbdCameraParams params;
  params.noise.hole_blobs = 0;
  params.lighting_enabled = false;
  RgbdCamera camera(params);
  const auto invalidShare = [&](Rgb8 color) {
    const RgbdFrame frame =
        camera.render({frontWall(1.5f, color)}, Eigen::Isometry3d::Identity(), 0.0);
    std::size_t invalid = 0;
    for (const float d : frame.depth_m) invalid += d == 0.0f ? 1 : 0;
    return static_cast<double>(invalid) / frame.depth_m.size();
  };
  EXPECT_NEAR(invalidShare(Rgb8{20, 20, 20}), params.noise.dark_invalid_fraction, 0.01);
  EXPECT_EQ(invalidShare(Rgb8{110, 40, 140}), 0.0);  // the worlds' purple curtain is not dark
  params.noise.dark_luminance_max = -1;
  camera = RgbdCamera(params);
  EXPECT_EQ(invalidShare(Rgb8{20, 20, 20}), 0.0);
}

TEST(D435Noise, AnOrganisedCloudGetsTheSameErrorsAsItsDepthImage) {
  // Every error on, mismatches included: the cloud's points move along their rays by exactly the
  // depth image's change, and its invalid points are NaN.
  D435NoiseParams p;
  p.mismatch_fraction = 0.05;
  p.edge_flying_fraction = 0.6;
  RgbdCameraParams params = noiseless();
  const std::vector<ColoredMesh> scene = {
      frontWall(3.0f, Rgb8{200, 200, 200}),
      boxMesh({-0.5f, -0.4f, 1.5f}, {0.5f, 0.4f, 2.0f}, Rgb8{15, 15, 15})};
  const RgbdFrame exact = RgbdCamera(params).render(scene, Eigen::Isometry3d::Identity(), 0.0);
  const CameraIntrinsics& k = exact.intrinsics;
  ColoredPointCloud organised;
  organised.resize(k.width * k.height);
  organised.colors = exact.color;
  for (int v = 0, i = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u, ++i) {
      const float z = exact.depth_m[static_cast<std::size_t>(i)];
      organised.points.col(i) = Eigen::Vector3f((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
    }
  }
  D435Noise noise(p);
  const ColoredPointCloud noisy = noise.apply(organised, k.width, k.height, 7);
  std::vector<float> depth = exact.depth_m;
  noise.apply(depth, k.width, k.height, D435Noise::rangePerDepth(k), exact.color, 7);
  std::size_t invalid = 0, moved = 0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const Eigen::Vector3f q = noisy.points.col(static_cast<Eigen::Index>(i));
    if (depth[i] == 0.0f) {
      ASSERT_TRUE(q.array().isNaN().all()) << i;
      ++invalid;
      continue;
    }
    ASSERT_NEAR(q.z(), depth[i], 1e-5f * depth[i]) << i;
    const Eigen::Vector3f p0 = organised.points.col(static_cast<Eigen::Index>(i));
    ASSERT_NEAR((q / q.z() - p0 / p0.z()).norm(), 0.0f, 1e-6f) << i;  // along its ray
    moved += std::abs(depth[i] - exact.depth_m[i]) > 0.2f ? 1 : 0;    // mismatches, flying
  }
  EXPECT_GT(invalid, depth.size() / 20);  // the dark box, holes, edges
  EXPECT_GT(moved, depth.size() / 100);
}

TEST(RgbdCamera, ObliquePlaneDepthMatchesTheRayPlaneIntersection) {
  RgbdCamera camera(noiseless());
  // A floor 0.5 m below the optical axis (optical y down = +0.5), from 0.1 m to 30 m ahead,
  // and a wall turned 40 deg about the vertical axis behind it.
  const float c40 = std::cos(40.f * static_cast<float>(M_PI) / 180.f);
  const float s40 = std::sin(40.f * static_cast<float>(M_PI) / 180.f);
  const Eigen::Vector3f n_wall(s40, 0.f, -c40);  // plane n . p = -c40 * 3 (through (0, 0, 3))
  const float d_wall = -3.f * c40;
  const auto onWall = [&](float x, float y) {
    return Eigen::Vector3f(x, y, (d_wall - n_wall.x() * x) / n_wall.z());
  };
  const std::vector<ColoredMesh> scene = {
      quadMesh({-30.f, 0.5f, 0.1f}, {30.f, 0.5f, 0.1f}, {30.f, 0.5f, 30.f}, {-30.f, 0.5f, 30.f},
               Rgb8{0, 128, 0}),
      quadMesh(onWall(-2.f, -3.f), onWall(2.f, -3.f), onWall(2.f, 0.5f), onWall(-2.f, 0.5f),
               Rgb8{255, 255, 255})};
  const RgbdFrame frame = camera.render(scene, Eigen::Isometry3d::Identity(), 0.0);
  const CameraIntrinsics& k = frame.intrinsics;
  std::size_t floor_px = 0, wall_px = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);  // z = 1
      const double z_wall = d_wall / n_wall.cast<double>().dot(ray);
      const Eigen::Vector3d p_wall = z_wall * ray;
      const bool on_wall = z_wall > 0 && std::abs(p_wall.x() * c40) <= 2.0 && p_wall.y() >= -3.0 &&
                           p_wall.y() <= 0.5;
      const double z_floor = ray.y() > 0 ? 0.5 / ray.y() : 1e9;
      const double z_true = on_wall ? std::min(z_wall, z_floor) : z_floor;
      const float d = frame.depth_m[pixel(k, u, v)];
      if (z_true > 4.0 || z_true < 0.2) {
        ASSERT_EQ(d, 0.0f) << u << "," << v;
        continue;
      }
      // Skip pixel centres within 0.01 px of the wall's outline (sub-pixel snapping).
      const double margin = 0.01 / k.fx * z_wall;
      if (on_wall && (std::abs(std::abs(p_wall.x() * c40) - 2.0) < margin ||
                      std::abs(p_wall.y() + 3.0) < margin || std::abs(p_wall.y() - 0.5) < margin)) {
        continue;
      }
      ASSERT_NEAR(d, z_true, 1e-3) << u << "," << v;
      (z_true == z_floor ? floor_px : wall_px)++;
    }
  }
  EXPECT_GT(floor_px, 10000u);
  EXPECT_GT(wall_px, 10000u);
  // The back-projected cloud lies on the two planes.
  const Eigen::Matrix3Xf& pts = frame.cloud_optical.points;
  for (Eigen::Index i = 0; i < pts.cols(); ++i) {
    const float floor_residual = std::abs(pts(1, i) - 0.5f);
    const float wall_residual = std::abs(n_wall.dot(pts.col(i)) - d_wall);
    ASSERT_LT(std::min(floor_residual, wall_residual), 1e-3f) << i;
  }
}

TEST(RgbdCamera, ColoursOfKnownObjectsAppearWhereExpected) {
  RgbdCamera camera(noiseless());
  const Rgb8 white{255, 255, 255}, brown{139, 90, 43}, purple{128, 0, 128};
  const std::vector<ColoredMesh> scene = {
      frontWall(3.5f, white), boxMesh({-1.2f, -0.4f, 2.0f}, {-0.6f, 0.4f, 2.6f}, brown),  // left
      boxMesh({0.6f, -0.4f, 2.0f}, {1.2f, 0.4f, 2.6f}, purple)};                          // right
  const RgbdFrame frame = camera.render(scene, Eigen::Isometry3d::Identity(), 0.0);
  const CameraIntrinsics& k = frame.intrinsics;
  const auto project = [&](float x, float y, float z) {
    return pixel(k, static_cast<int>(std::lround(k.cx + k.fx * x / z)),
                 static_cast<int>(std::lround(k.cy + k.fy * y / z)));
  };
  EXPECT_EQ(frame.color[project(-0.9f, 0.f, 2.f)], brown);
  EXPECT_EQ(frame.color[project(0.9f, 0.f, 2.f)], purple);
  EXPECT_EQ(frame.color[project(0.f, 0.f, 3.5f)], white);
  EXPECT_EQ(frame.color[project(0.f, 1.0f, 3.5f)], white);  // below the boxes
  EXPECT_NEAR(frame.depth_m[project(-0.9f, 0.f, 2.f)], 2.0f, 1e-3f);
  // Every cloud point carries its pixel's colour: count the box colours in the cloud.
  std::size_t brown_points = 0, purple_points = 0;
  for (const Rgb8 c : frame.cloud_optical.colors) {
    brown_points += c == brown;
    purple_points += c == purple;
  }
  // Front face 0.6 x 0.8 m at 2 m: (0.6 fx / 2) x (0.8 fy / 2) ~ 50 x 87 px, plus the side face.
  EXPECT_GT(brown_points, 4000u);
  EXPECT_GT(purple_points, 4000u);
  EXPECT_NEAR(static_cast<double>(brown_points), static_cast<double>(purple_points), 50.0);
}

TEST(RgbdCamera, LightingVariesTheSameMaterialWithOrientation) {
  RgbdCameraParams params = noiseless();
  params.lighting_enabled = true;
  params.light_direction_world = Eigen::Vector3d(0.0, 0.0, 1.0);  // along the optical axis
  RgbdCamera camera(params);
  const Rgb8 brown{139, 90, 43};
  // Box seen slightly from the left: the front face (normal -z) faces the light fully, the side
  // face (normal -x) is edge-on to it.
  const RgbdFrame frame = camera.render({boxMesh({0.3f, -0.3f, 2.0f}, {0.9f, 0.3f, 2.6f}, brown)},
                                        Eigen::Isometry3d::Identity(), 0.0);
  const CameraIntrinsics& k = frame.intrinsics;
  const auto at = [&](float x, float y, float z) {
    return frame.color[pixel(k, static_cast<int>(std::lround(k.cx + k.fx * x / z)),
                             static_cast<int>(std::lround(k.cy + k.fy * y / z)))];
  };
  EXPECT_EQ(at(0.6f, 0.f, 2.0f), brown);  // ambient + diffuse = 1
  const Rgb8 side = at(0.3f, 0.f, 2.3f);  // 0.75 * colour
  EXPECT_EQ(side, (Rgb8{104, 68, 32}));

  // The default light (travelling along (0.3, 0.2, -1) in the world) on a floor seen by a forward
  // camera: 0.75 + 0.25 * 1 / |(0.3, 0.2, -1)| = 0.985 of the colour.
  RgbdCameraParams defaults = noiseless();
  defaults.lighting_enabled = true;
  RgbdCamera lit(defaults);
  const RgbdFrame floor =
      lit.render({quadMesh({-10.f, -10.f, 0.f}, {10.f, -10.f, 0.f}, {10.f, 10.f, 0.f},
                           {-10.f, 10.f, 0.f}, Rgb8{200, 100, 0})},
                 forwardCamera({0.0, 0.0, 0.3}), 0.0);
  const double k_floor = 0.75 + 0.25 / std::sqrt(0.09 + 0.04 + 1.0);
  EXPECT_EQ(floor.color[pixel(k, 160, 200)],
            (Rgb8{static_cast<std::uint8_t>(std::lround(200 * k_floor)),
                  static_cast<std::uint8_t>(std::lround(100 * k_floor)), 0}));
}

TEST(RgbdCamera, WallThroughTheNearPlaneStillFillsTheImage) {
  RgbdCamera camera(noiseless());
  // A side wall 0.4 m to the right from 3 m behind the camera to 10 m ahead, and a floor
  // through the near plane likewise: together they must cover their image halves to the edge.
  const std::vector<ColoredMesh> scene = {
      quadMesh({0.4f, -5.f, -3.f}, {0.4f, 5.f, -3.f}, {0.4f, 5.f, 10.f}, {0.4f, -5.f, 10.f},
               Rgb8{255, 255, 255}),
      quadMesh({-5.f, 0.3f, -3.f}, {0.4f, 0.3f, -3.f}, {0.4f, 0.3f, 10.f}, {-5.f, 0.3f, 10.f},
               Rgb8{0, 128, 0})};
  const RgbdFrame frame = camera.render(scene, Eigen::Isometry3d::Identity(), 0.0);
  EXPECT_GT(camera.lastStats().clipped, 0u);
  const CameraIntrinsics& k = frame.intrinsics;
  std::size_t checked = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double rx = (u - k.cx) / k.fx, ry = (v - k.cy) / k.fy;
      const double z_wall = rx > 0 ? 0.4 / rx : 1e9;
      const double z_floor = ry > 0 ? 0.3 / ry : 1e9;
      const bool wall_hit = rx > 0 && z_wall <= 10.0 && std::abs(ry * z_wall) <= 5.0;
      const bool floor_hit = ry > 0 && z_floor <= 10.0 && rx * z_floor >= -5.0;
      double z_true = 1e9;
      Rgb8 expected{0, 0, 0};
      if (wall_hit) {
        z_true = z_wall;
        expected = Rgb8{255, 255, 255};
      }
      if (floor_hit && z_floor < z_true) {
        z_true = z_floor;
        expected = Rgb8{0, 128, 0};
      }
      // Leave out the far ends of the quads and the wall/floor corner line (sub-pixel snapping).
      if (z_true > 9.0 || std::abs(z_wall - z_floor) < 0.02) continue;
      ASSERT_EQ(frame.color[pixel(k, u, v)], expected) << u << "," << v;
      const float d = frame.depth_m[pixel(k, u, v)];
      if (z_true >= 0.2 && z_true <= 4.0) {
        ASSERT_NEAR(d, z_true, 1e-3) << u << "," << v;
      } else {
        ASSERT_EQ(d, 0.0f) << u << "," << v;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, static_cast<std::size_t>(k.width * k.height / 2));
}

TEST(RgbdCamera, BackProjectedCloudEqualsAnalyticPoints) {
  RgbdCamera camera(noiseless());
  const float z = 1.5f;
  const RgbdFrame frame =
      camera.render({frontWall(z, Rgb8{10, 20, 30})}, Eigen::Isometry3d::Identity(), 0.0);
  const CameraIntrinsics& k = frame.intrinsics;
  ASSERT_EQ(frame.cloud_optical.size(), k.width * k.height);
  ASSERT_EQ(frame.cloud_optical.colors.size(), static_cast<std::size_t>(k.width * k.height));
  // Valid pixels in row-major order: point i is pixel (i % w, i / w).
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Index i = static_cast<Eigen::Index>(pixel(k, u, v));
      const Eigen::Vector3f expected(static_cast<float>((u - k.cx) / k.fx * z),
                                     static_cast<float>((v - k.cy) / k.fy * z), z);
      ASSERT_LT((frame.cloud_optical.points.col(i) - expected).norm(), 1e-3f) << u << "," << v;
      ASSERT_EQ(frame.cloud_optical.colors[static_cast<std::size_t>(i)], (Rgb8{10, 20, 30}));
    }
  }
  // The corners span the field of view: x/z = tan(43.5 deg) at the image edge (minus half a pixel).
  const Eigen::Vector3f corner = frame.cloud_optical.points.col(k.width - 1);
  EXPECT_NEAR(corner.x() / corner.z(), (k.width - 1 - k.cx) / k.fx, 1e-5);
  EXPECT_NEAR(corner.y() / corner.z(), -k.cy / k.fy, 1e-5);
}

TEST(RgbdCamera, OutOfRangeReturnsZeroDepthAndNoPoint) {
  // Noise on: out-of-range must still be exactly 0.
  const Rgb8 grey{90, 90, 90};
  for (const float z : {4.2f, 0.15f}) {
    RgbdCameraParams params;
    params.lighting_enabled = false;
    RgbdCamera cam(params);
    // The too-near wall also hides a wall in range behind it: no depth anywhere.
    std::vector<ColoredMesh> scene = {frontWall(z, grey)};
    if (z < 1.0f) scene.push_back(frontWall(2.0f, Rgb8{1, 2, 3}));
    const RgbdFrame frame = cam.render(scene, Eigen::Isometry3d::Identity(), 0.0);
    for (const float d : frame.depth_m) ASSERT_EQ(d, 0.0f) << "z = " << z;
    EXPECT_EQ(frame.cloud_optical.size(), 0) << "z = " << z;
    EXPECT_EQ(frame.color[0], grey) << "z = " << z;
  }
  // Nothing at all: background colour, no depth.
  RgbdCameraParams params;
  params.background_color = Rgb8{5, 6, 7};
  RgbdCamera empty(params);
  const RgbdFrame frame = empty.render({}, Eigen::Isometry3d::Identity(), 0.0);
  EXPECT_EQ(frame.color[123], (Rgb8{5, 6, 7}));
  EXPECT_EQ(frame.cloud_optical.size(), 0);
  EXPECT_EQ(frame.depth_m[123], 0.0f);
}

TEST(RgbdCamera, GeometryBehindTheCameraIsCulled) {
  RgbdCamera camera(noiseless());
  const RgbdFrame frame =
      camera.render({boxMesh({-1.f, -1.f, -3.f}, {1.f, 1.f, -2.f}, Rgb8{9, 9, 9})},
                    Eigen::Isometry3d::Identity(), 0.0);
  EXPECT_EQ(camera.lastStats().culled, 12u);
  EXPECT_EQ(frame.cloud_optical.size(), 0);
}

// A curtain of nu x nv nodes in the plane z = z0 (optical frame), bulged toward the camera by
// `bulge` [m] at its centre, like cloth pushed by the bumper.
ColoredMesh cloth(float z0, float bulge, Rgb8 color) {
  const int nu = 20, nv = 12;
  ColoredMesh m;
  m.vertices_world.resize(3, nu * nv);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const float s = static_cast<float>(i) / (nu - 1), t = static_cast<float>(j) / (nv - 1);
      const float bump =
          bulge * std::sin(static_cast<float>(M_PI) * s) * std::sin(static_cast<float>(M_PI) * t);
      m.vertices_world.col(j * nu + i) = Eigen::Vector3f(-0.5f + s, -0.3f + 0.6f * t, z0 - bump);
    }
  }
  for (int j = 0; j + 1 < nv; ++j) {
    for (int i = 0; i + 1 < nu; ++i) {
      const int a = j * nu + i;
      m.triangles.insert(m.triangles.end(), {a, a + 1, a + nu + 1, a, a + nu + 1, a + nu});
      m.triangle_colors.insert(m.triangle_colors.end(), {color, color});
    }
  }
  return m;
}

TEST(RgbdCamera, ClothAppearsAsItDeformsAndFromBothSides) {
  RgbdCamera camera(noiseless());
  const Rgb8 purple{128, 0, 128};
  const CameraIntrinsics& k = camera.intrinsics();
  const std::size_t centre = pixel(k, 160, 120);
  const RgbdFrame flat = camera.render({frontWall(3.0f, Rgb8{1, 1, 1}), cloth(1.0f, 0.0f, purple)},
                                       Eigen::Isometry3d::Identity(), 0.0);
  EXPECT_EQ(flat.color[centre], purple);
  EXPECT_NEAR(flat.depth_m[centre], 1.0f, 1e-3f);
  // The same mesh with its nodes moved: the image follows the new vertex positions.
  const RgbdFrame pushed =
      camera.render({frontWall(3.0f, Rgb8{1, 1, 1}), cloth(1.0f, 0.3f, purple)},
                    Eigen::Isometry3d::Identity(), 0.1);
  EXPECT_NEAR(pushed.depth_m[centre], 0.7f, 0.01f);  // the bulge's apex, between nodes
  // Seen from behind (camera turned around, cloth behind it): two-sided, so still drawn.
  Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
  behind.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  behind.translation() = Eigen::Vector3d(0.0, 0.0, 2.0);  // at z = 2 looking back along -z
  const RgbdFrame back = camera.render({cloth(1.0f, 0.0f, purple)}, behind, 0.2);
  EXPECT_EQ(back.color[centre], purple);
  EXPECT_NEAR(back.depth_m[centre], 1.0f, 1e-3f);
}

TEST(RgbdCamera, InvalidParamsThrowNamingTheField) {
  const auto message = [](const RgbdCameraParams& p) {
    try {
      RgbdCamera camera(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  struct Case {
    const char* field;
    void (*spoil)(RgbdCameraParams&);
  };
  const Case cases[] = {
      {"width", [](RgbdCameraParams& p) { p.width = 0; }},
      {"height", [](RgbdCameraParams& p) { p.height = -3; }},
      {"horizontal_fov_deg", [](RgbdCameraParams& p) { p.horizontal_fov_deg = 180.0; }},
      {"vertical_fov_deg", [](RgbdCameraParams& p) { p.vertical_fov_deg = 0.0; }},
      {"min_range_m", [](RgbdCameraParams& p) { p.min_range_m = -0.1; }},
      {"max_range_m", [](RgbdCameraParams& p) { p.max_range_m = 0.1; }},
      {"rate_Hz", [](RgbdCameraParams& p) { p.rate_Hz = 0.0; }},
      {"noise/sigma_base_m", [](RgbdCameraParams& p) { p.noise.sigma_base_m = -1e-3; }},
      {"noise/edge_hole_fraction", [](RgbdCameraParams& p) { p.noise.edge_hole_fraction = 1.5; }},
      {"near_clip_m", [](RgbdCameraParams& p) { p.near_clip_m = 0.5; }},
      {"light_direction_world", [](RgbdCameraParams& p) { p.light_direction_world.setZero(); }},
      {"ambient", [](RgbdCameraParams& p) { p.ambient = 1.5; }},
      {"diffuse", [](RgbdCameraParams& p) { p.diffuse = std::nan(""); }},
  };
  for (const Case& c : cases) {
    RgbdCameraParams p;
    c.spoil(p);
    EXPECT_NE(p.validate().find(c.field), std::string::npos) << c.field;
    EXPECT_NE(message(p).find(c.field), std::string::npos) << c.field;
  }
  EXPECT_TRUE(RgbdCameraParams{}.validate().empty());
}

TEST(RgbdCamera, MalformedMeshThrowsNamingTheMesh) {
  RgbdCamera camera;
  ColoredMesh bad = frontWall(2.0f, Rgb8{});
  bad.triangle_colors.pop_back();
  try {
    camera.render({frontWall(1.0f, Rgb8{}), bad}, Eigen::Isometry3d::Identity(), 0.0);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scene_world[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("triangle_colors"), std::string::npos) << e.what();
  }
}

TEST(RgbdCamera, SameSeedGivesTheSameFramesAndOtherSeedsDiffer) {
  const std::vector<ColoredMesh> scene = {
      frontWall(2.5f, Rgb8{100, 100, 100}),
      boxMesh({-0.5f, -0.5f, 1.5f}, {0.5f, 0.5f, 2.f}, Rgb8{200, 0, 0})};
  RgbdCameraParams params;
  RgbdCamera a(params), b(params);
  params.seed = 2;
  RgbdCamera c(params);
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const RgbdFrame a1 = a.render(scene, T, 0.0), a2 = a.render(scene, T, 0.2);
  const RgbdFrame b1 = b.render(scene, T, 0.0), b2 = b.render(scene, T, 0.2);
  const RgbdFrame c1 = c.render(scene, T, 0.0);
  EXPECT_EQ(a1.depth_m, b1.depth_m);
  EXPECT_EQ(a2.depth_m, b2.depth_m);
  EXPECT_TRUE(a1.cloud_optical.points == b1.cloud_optical.points);
  EXPECT_NE(a1.depth_m, a2.depth_m);  // fresh noise every frame
  EXPECT_NE(a1.depth_m, c1.depth_m);  // and per seed
  for (std::size_t i = 0; i < a1.color.size(); ++i) ASSERT_EQ(a1.color[i], c1.color[i]);
}

TEST(RgbdCamera, RenderIntoAFrameReusesItsStorage) {
  RgbdCamera camera(noiseless());  // the same valid-pixel count every frame
  RgbdFrame frame;
  const std::vector<ColoredMesh> scene = {frontWall(2.0f, Rgb8{1, 1, 1})};
  camera.render(scene, Eigen::Isometry3d::Identity(), 0.0, frame);
  const Rgb8* color = frame.color.data();
  const float* depth = frame.depth_m.data();
  const float* points = frame.cloud_optical.points.data();
  for (int i = 0; i < 3; ++i) camera.render(scene, Eigen::Isometry3d::Identity(), 0.2 * i, frame);
  EXPECT_EQ(frame.color.data(), color);
  EXPECT_EQ(frame.depth_m.data(), depth);
  EXPECT_EQ(frame.cloud_optical.points.data(), points);  // same valid-pixel count
  EXPECT_DOUBLE_EQ(frame.stamp_s, 0.4);
}

TEST(RgbdCamera, CustomResolutionScalesTheIntrinsics) {
  RgbdCameraParams params = noiseless();
  params.width = 640;
  params.height = 480;
  RgbdCamera camera(params);
  EXPECT_NEAR(camera.intrinsics().fx, 2.0 * RgbdCamera().intrinsics().fx, 1e-9);
  const RgbdFrame frame =
      camera.render({frontWall(1.0f, Rgb8{1, 1, 1})}, Eigen::Isometry3d::Identity(), 0.0);
  EXPECT_EQ(frame.depth_m.size(), 640u * 480u);
  EXPECT_EQ(frame.cloud_optical.size(), 640 * 480);
}

}  // namespace
}  // namespace haptic_exploration::sim
