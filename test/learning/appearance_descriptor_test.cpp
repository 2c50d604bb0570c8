#include "haptic_exploration/learning/appearance_descriptor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

namespace haptic_exploration {
namespace {

cv::Vec3b directLab8(Rgb8 c) {
  cv::Mat rgb(1, 1, CV_8UC3, cv::Scalar(c.r, c.g, c.b)), lab;
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
  return lab.at<cv::Vec3b>(0, 0);
}

double kernelLexp1(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::exp(-(a - b).norm());  // eq. (19) with sigma_exp = l_exp = 1
}

// The sim's shading (simcam Rasterizer): colour * (0.75 + 0.25 |cos|), rounded, clamped.
Rgb8 shade(Rgb8 c, float k) {
  const auto s = [k](std::uint8_t v) {
    return static_cast<std::uint8_t>(std::min(255.0f, std::round(static_cast<float>(v) * k)));
  };
  return {s(c.r), s(c.g), s(c.b)};
}

constexpr Rgb8 kPurpleFabric{110, 50, 140};
constexpr Rgb8 kBrownWood{150, 100, 60};
constexpr Rgb8 kWhiteWall{230, 230, 230};

TEST(AppearanceDescriptor, CachedLabEqualsCvtColorExactly) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> u(0, 255);
  std::vector<Rgb8> colours;
  for (int i = 0; i < 20000; ++i) {
    colours.push_back({static_cast<std::uint8_t>(u(rng)), static_cast<std::uint8_t>(u(rng)),
                       static_cast<std::uint8_t>(u(rng))});
  }
  for (int r : {0, 15, 16, 255})  // block corners and edges
    for (int g : {0, 15, 16, 255})
      for (int b : {0, 15, 16, 255})
        colours.push_back({static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                           static_cast<std::uint8_t>(b)});
  for (const Rgb8 c : colours) {
    const cv::Vec3b ref = directLab8(c);
    const LabColor lab = labColor(c);
    ASSERT_DOUBLE_EQ(lab.L, ref[0] * 100.0 / 255.0);
    ASSERT_DOUBLE_EQ(lab.a, ref[1] - 128.0);
    ASSERT_DOUBLE_EQ(lab.b, ref[2] - 128.0);
    const Eigen::Vector2d ab = abDescriptor(c);
    ASSERT_DOUBLE_EQ(ab.x(), (ref[1] - 128.0) / kAbDescriptorScale);
    ASSERT_DOUBLE_EQ(ab.y(), (ref[2] - 128.0) / kAbDescriptorScale);
  }
}

TEST(AppearanceDescriptor, KnownColoursHaveTextbookLab) {
  // CIE L*a*b* (D65) of sRGB primaries: red (53, 80, 67), green (88, -86, 83), blue
  // (32, 79, -108); greys have a* = b* = 0. 8-bit output is rounded to 1 unit (L to 100/255).
  const LabColor white = labColor({255, 255, 255});
  EXPECT_NEAR(white.L, 100.0, 0.5);
  EXPECT_EQ(white.a, 0.0);
  EXPECT_EQ(white.b, 0.0);
  const LabColor red = labColor({255, 0, 0});
  EXPECT_NEAR(red.L, 53.2, 0.6);
  EXPECT_NEAR(red.a, 80.1, 1.0);
  EXPECT_NEAR(red.b, 67.2, 1.0);
  const LabColor blue = labColor({0, 0, 255});
  EXPECT_NEAR(blue.L, 32.3, 0.6);
  EXPECT_NEAR(blue.a, 79.2, 1.0);
  EXPECT_NEAR(blue.b, -107.9, 1.0);
  EXPECT_EQ(abDescriptor({128, 128, 128}), Eigen::Vector2d::Zero());
  EXPECT_NEAR(abDescriptor({255, 0, 0}).x(), 80.1 / kAbDescriptorScale, 1.0 / kAbDescriptorScale);
}

TEST(AppearanceDescriptor, ScaleSeparatesIndoorMaterialsAtUnitLengthscale) {
  const Eigen::Vector2d purple = abDescriptor(kPurpleFabric);
  const Eigen::Vector2d wood = abDescriptor(kBrownWood);
  const Eigen::Vector2d wall = abDescriptor(kWhiteWall);
  EXPECT_LT(kernelLexp1(purple, wood), 0.1);
  EXPECT_LT(kernelLexp1(purple, wall), 0.1);
  EXPECT_LT(kernelLexp1(wood, wall), 0.1);
  // also under any pair of sim lightings
  for (float ka = 0.75f; ka <= 1.0f; ka += 0.05f) {
    for (float kb = 0.75f; kb <= 1.0f; kb += 0.05f) {
      EXPECT_LT(
          kernelLexp1(abDescriptor(shade(kBrownWood, ka)), abDescriptor(shade(kWhiteWall, kb))),
          0.1);
      EXPECT_LT(
          kernelLexp1(abDescriptor(shade(kPurpleFabric, ka)), abDescriptor(shade(kBrownWood, kb))),
          0.1);
    }
  }
}

TEST(AppearanceDescriptor, SameMaterialUnderSimLightingStaysClose) {
  for (const Rgb8 material : {kPurpleFabric, kBrownWood, kWhiteWall}) {
    for (float k = 0.75f; k <= 1.0001f; k += 0.01f) {
      EXPECT_GT(kernelLexp1(abDescriptor(material), abDescriptor(shade(material, k))), 0.3)
          << "shade " << k;
    }
  }
}

TEST(AppearanceDescriptor, PrototypesAreTheirOwnNearestAndTypicalColoursMapSensibly) {
  for (int i = 0; i < kColorPrototypeCount; ++i) {
    const auto p = static_cast<ColorPrototype>(i);
    EXPECT_EQ(nearestPrototype(prototypeColor(p)), p) << prototypeName(p);
  }
  EXPECT_EQ(nearestPrototype({80, 110, 40}), ColorPrototype::kGreen);  // grass
  EXPECT_EQ(nearestPrototype({20, 20, 25}), ColorPrototype::kBlack);
  EXPECT_EQ(nearestPrototype({240, 240, 235}), ColorPrototype::kWhite);
  EXPECT_EQ(nearestPrototype({130, 70, 20}), ColorPrototype::kBrown);
  EXPECT_EQ(nearestPrototype({200, 30, 40}), ColorPrototype::kRed);
  EXPECT_EQ(nearestPrototype({30, 40, 200}), ColorPrototype::kBlue);
  EXPECT_EQ(nearestPrototype({220, 40, 220}), ColorPrototype::kMagenta);
  EXPECT_EQ(nearestPrototype({120, 118, 112}), ColorPrototype::kGrey);  // rock
}

TEST(AppearanceDescriptor, HistogramDiscHas29CellsAtTable3Defaults) {
  const auto offsets = histogramDiscOffsets({});
  EXPECT_EQ(offsets.size(), 29u);  // all (dx, dy) with dx^2 + dy^2 <= 9
  for (const CellIndex d : offsets) EXPECT_LE(d.x * d.x + d.y * d.y, 9);
}

TEST(AppearanceDescriptor, HistogramCountsObservedCellsWithinRadius) {
  GridLayer<Rgb8> colors({0, 0}, 20, 20, Rgb8{0, 128, 0});
  GridLayer<std::uint8_t> observed({0, 0}, 20, 20, 1);
  // A red column at x = 10 and a brown cell just outside the disc around (10, 10).
  for (int y = 0; y < 20; ++y) colors[{10, y}] = Rgb8{255, 0, 0};
  colors[{14, 10}] = Rgb8{150, 75, 0};
  // Two unobserved cells inside the disc.
  observed[{9, 9}] = 0;
  observed[{11, 11}] = 0;
  const auto h = histogramDescriptor(colors, observed, {10, 10});
  ASSERT_TRUE(h.has_value());
  // 29 disc cells - 2 unobserved = 27; the red column contributes dy = -3..3 -> 7 cells.
  EXPECT_NEAR((*h)[static_cast<int>(ColorPrototype::kRed)], 7.0 / 27.0, 1e-12);
  EXPECT_NEAR((*h)[static_cast<int>(ColorPrototype::kGreen)], 20.0 / 27.0, 1e-12);
  EXPECT_EQ((*h)[static_cast<int>(ColorPrototype::kBrown)], 0.0);
  EXPECT_NEAR(h->sum(), 1.0, 1e-12);
  // At the window corner only the in-window quarter counts.
  const auto corner = histogramDescriptor(colors, observed, {0, 0});
  ASSERT_TRUE(corner.has_value());
  EXPECT_NEAR(corner->sum(), 1.0, 1e-12);
  GridLayer<std::uint8_t> none({0, 0}, 20, 20, 0);
  EXPECT_FALSE(histogramDescriptor(colors, none, {10, 10}).has_value());
  GridLayer<std::uint8_t> other({1, 0}, 20, 20, 1);
  EXPECT_THROW(histogramDescriptor(colors, other, {10, 10}), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
