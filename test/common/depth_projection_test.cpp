#include "haptic_exploration/common/depth_projection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace he = haptic_exploration;

namespace {

he::CameraIntrinsics intrinsics3x2() {
  he::CameraIntrinsics k;
  k.width = 3;
  k.height = 2;
  k.fx = 2.0;
  k.fy = 4.0;
  k.cx = 1.0;
  k.cy = 0.5;
  return k;
}

// Row-major 3 x 2: two pixels without a return (0 and NaN); colour i has red 10 i.
const std::vector<float>& depth3x2() {
  static const std::vector<float> depth{2.0f, 0.0f, 1.0f, std::numeric_limits<float>::quiet_NaN(),
                                        4.0f, 3.0f};
  return depth;
}
std::vector<he::Rgb8> color3x2() {
  std::vector<he::Rgb8> color(6);
  for (std::size_t i = 0; i < color.size(); ++i) color[i] = he::Rgb8{std::uint8_t(10 * i), 0, 0};
  return color;
}

}  // namespace

TEST(DepthProjection, PinholeBackProjectionOfTheValidPixels) {
  const he::CameraIntrinsics k = intrinsics3x2();
  const std::vector<float>& depth = depth3x2();
  const std::vector<he::Rgb8> color = color3x2();
  he::ColoredPointCloud cloud;
  he::projectDepthImage(k, depth, color, cloud);
  ASSERT_EQ(cloud.size(), 4);
  // (u, v) = (0, 0), z = 2: x = (0 - 1) 2 / 2 = -1, y = (0 - 0.5) 2 / 4 = -0.25.
  EXPECT_FLOAT_EQ(cloud.points(0, 0), -1.0f);
  EXPECT_FLOAT_EQ(cloud.points(1, 0), -0.25f);
  EXPECT_FLOAT_EQ(cloud.points(2, 0), 2.0f);
  EXPECT_EQ(cloud.colors[0].r, 0);
  // (2, 0), z = 1: x = 0.5, y = -0.125.
  EXPECT_FLOAT_EQ(cloud.points(0, 1), 0.5f);
  EXPECT_FLOAT_EQ(cloud.points(1, 1), -0.125f);
  EXPECT_EQ(cloud.colors[1].r, 20);
  // (1, 1), z = 4: x = 0, y = 0.5.
  EXPECT_FLOAT_EQ(cloud.points(0, 2), 0.0f);
  EXPECT_FLOAT_EQ(cloud.points(1, 2), 0.5f);
  EXPECT_EQ(cloud.colors[2].r, 40);
  // (2, 1), z = 3: x = 1.5, y = 0.375.
  EXPECT_FLOAT_EQ(cloud.points(0, 3), 1.5f);
  EXPECT_FLOAT_EQ(cloud.points(1, 3), 0.375f);
  EXPECT_EQ(cloud.colors[3].r, 50);
}

TEST(DepthProjection, MismatchedSizesAndBadFocalLengthsAreRefused) {
  he::CameraIntrinsics k = intrinsics3x2();
  he::ColoredPointCloud cloud;
  const std::vector<he::Rgb8> color(6);
  EXPECT_THROW(he::projectDepthImage(k, std::vector<float>(5, 1.0f), color, cloud),
               std::invalid_argument);
  EXPECT_THROW(
      he::projectDepthImage(k, std::vector<float>(6, 1.0f), std::vector<he::Rgb8>(2), cloud),
      std::invalid_argument);
  k.fx = 0.0;
  try {
    he::projectDepthImage(k, std::vector<float>(6, 1.0f), color, cloud);
    FAIL() << "fx = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos);
  }
}

TEST(DepthProjection, TheOrganisedCloudKeepsEveryPixelInPlace) {
  const he::CameraIntrinsics k = intrinsics3x2();
  const std::vector<float>& depth = depth3x2();
  const std::vector<he::Rgb8> color = color3x2();
  he::ColoredPointCloud cloud;
  he::projectDepthImageOrganized(k, depth, color, cloud);
  ASSERT_EQ(cloud.size(), 6);
  EXPECT_TRUE(std::isnan(cloud.points(2, 1)));
  EXPECT_TRUE(std::isnan(cloud.points(0, 3)));
  // (u, v) = (1, 1), z = 4: x = (1 - 1) 4 / 2 = 0, y = (1 - 0.5) 4 / 4 = 0.5.
  EXPECT_FLOAT_EQ(cloud.points(0, 4), 0.0f);
  EXPECT_FLOAT_EQ(cloud.points(1, 4), 0.5f);
  EXPECT_FLOAT_EQ(cloud.points(2, 4), 4.0f);
  EXPECT_EQ(cloud.colors[4].r, 40);
  // The valid points are those of the valid-pixel cloud, in the same order.
  he::ColoredPointCloud valid;
  he::projectDepthImage(k, depth, color, valid);
  Eigen::Index j = 0;
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    if (std::isnan(cloud.points(2, i))) continue;
    EXPECT_EQ(cloud.points.col(i), valid.points.col(j++)) << "pixel " << i;
  }
  EXPECT_EQ(j, valid.size());
  EXPECT_THROW(he::projectDepthImageOrganized(k, std::vector<float>(5, 1.0f), color, cloud),
               std::invalid_argument);
}
