#include "image_conversions.hpp"

#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <limits>
#include <random>

namespace haptic_exploration::nodes {
namespace {

TEST(ImageConversion, ColourRoundTripIsExact) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<Rgb8> color(6 * 4);
  for (auto& c : color) {
    c = Rgb8{static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
             static_cast<std::uint8_t>(byte(rng))};
  }
  const auto msg = toColorImage(color, 6, 4, std_msgs::Header());
  EXPECT_EQ(msg.encoding, sensor_msgs::image_encodings::RGB8);
  EXPECT_EQ(msg.step, 18u);
  EXPECT_EQ(fromColorImage(msg), color);
  EXPECT_THROW(toColorImage(color, 5, 4, std_msgs::Header()), std::invalid_argument);
}

TEST(ImageConversion, Bgr8IsSwappedToRgb) {
  auto msg = toColorImage({Rgb8{1, 2, 3}}, 1, 1, std_msgs::Header());
  msg.encoding = sensor_msgs::image_encodings::BGR8;
  EXPECT_EQ(fromColorImage(msg)[0], (Rgb8{3, 2, 1}));
  msg.encoding = sensor_msgs::image_encodings::MONO8;
  EXPECT_THROW(fromColorImage(msg), std::invalid_argument);
}

TEST(ImageConversion, DepthIsRealsenseMillimetresAndRoundTripsToTheMillimetre) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> depth_m = {0.0f, 0.2f, 1.2345f, 3.9996f, nan, -1.0f};
  const auto msg = toDepthImage(depth_m, 3, 2, std_msgs::Header());
  EXPECT_EQ(msg.encoding, sensor_msgs::image_encodings::TYPE_16UC1);
  EXPECT_EQ(msg.step, 6u);
  const std::uint16_t* mm = reinterpret_cast<const std::uint16_t*>(msg.data.data());
  EXPECT_EQ(mm[1], 200);
  EXPECT_EQ(mm[2], 1235);  // rounded, not truncated
  const auto back = fromDepthImage(msg);
  ASSERT_EQ(back.size(), depth_m.size());
  EXPECT_EQ(back[0], 0.0f);
  EXPECT_NEAR(back[2], 1.2345f, 0.0005f);
  EXPECT_NEAR(back[3], 3.9996f, 0.0005f);
  EXPECT_EQ(back[4], 0.0f);  // NaN is "no return"
  EXPECT_EQ(back[5], 0.0f);  // so is a negative depth
}

TEST(ImageConversion, Float32DepthIsMetres) {
  sensor_msgs::Image msg;
  msg.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
  msg.width = 2;
  msg.height = 1;
  msg.step = 12;  // padded row
  msg.data.resize(12);
  const float values[2] = {1.5f, std::numeric_limits<float>::quiet_NaN()};
  std::memcpy(msg.data.data(), values, 8);
  const auto depth = fromDepthImage(msg);
  EXPECT_EQ(depth, (std::vector<float>{1.5f, 0.0f}));
  msg.data.resize(8);
  msg.height = 2;
  EXPECT_THROW(fromDepthImage(msg), std::invalid_argument);
}

TEST(ImageConversion, CameraInfoRoundTripsIntrinsics) {
  CameraIntrinsics in;
  in.width = 320;
  in.height = 240;
  in.fx = 168.5;
  in.fy = 216.3;
  in.cx = 159.5;
  in.cy = 119.5;
  const auto msg = toCameraInfo(in, std_msgs::Header());
  EXPECT_EQ(msg.distortion_model, "plumb_bob");
  EXPECT_DOUBLE_EQ(msg.P[0], 168.5);
  EXPECT_DOUBLE_EQ(msg.P[6], 119.5);
  const auto out = fromCameraInfo(msg);
  EXPECT_EQ(out.width, 320);
  EXPECT_EQ(out.height, 240);
  EXPECT_DOUBLE_EQ(out.fx, in.fx);
  EXPECT_DOUBLE_EQ(out.fy, in.fy);
  EXPECT_DOUBLE_EQ(out.cx, in.cx);
  EXPECT_DOUBLE_EQ(out.cy, in.cy);
  EXPECT_THROW(fromCameraInfo(sensor_msgs::CameraInfo()), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration::nodes
