#include "haptic_exploration/exploration/information_gain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_support/information_gain_scenes.hpp"

namespace haptic_exploration {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

InformationGainParams params() {
  InformationGainParams p;
  p.sensor_range_m = 2.0;
  p.camera_height_m = 0.3;
  p.resolution_m = 0.05;
  return p;
}

TEST(CellInformation, CountsUnknownNeighboursAsEq7) {
  EXPECT_FLOAT_EQ(cellInformation(0), 1.f / 9.f);
  EXPECT_FLOAT_EQ(cellInformation(8), 1.f);
  // 3 x 3 known floor except the centre and its right neighbour.
  GridLayer<float> e({0, 0}, 3, 3, 0.f);
  e[CellIndex{1, 1}] = kUnknown;
  e[CellIndex{2, 1}] = kUnknown;
  const GridLayer<float> info = cellInformationLayer(e);
  EXPECT_FLOAT_EQ((info[CellIndex{1, 1}]), 2.f / 9.f);  // one unknown neighbour
  // (2,1) sits on the border: (1,1) plus three cells outside the layer are unknown.
  EXPECT_FLOAT_EQ((info[CellIndex{2, 1}]), 5.f / 9.f);
  EXPECT_FLOAT_EQ((info[CellIndex{0, 0}]), 0.f);  // known cells carry no information
}

// Flat known floor of `w` x `h` cells at height 0.
GridLayer<float> floorLayer(int w, int h) { return GridLayer<float>({0, 0}, w, h, 0.f); }

TEST(InformationGainField, SingleUnknownCellInRangeGivesOneNinthAsEq8) {
  GridLayer<float> e = floorLayer(100, 100);
  e[CellIndex{70, 50}] = kUnknown;  // 1 m from the source at (50, 50)
  const GridLayer<std::uint8_t> trav({0, 0}, 100, 100, 1);
  InformationGainField field(params());
  const GridLayer<float>& gain = field.compute(e, trav);
  EXPECT_FLOAT_EQ((gain[CellIndex{50, 50}]), 1.f / 9.f);
  // 2.5 m away: outside delta_sensor.
  EXPECT_FLOAT_EQ((gain[CellIndex{20, 50}]), 0.f);
  // Exactly 2 m (40 cells) away is still inside the sensor disc.
  EXPECT_FLOAT_EQ((gain[CellIndex{30, 50}]), 1.f / 9.f);
}

TEST(InformationGainField, WallHidesTheCellsBehindIt) {
  // Source (10, 50); wall across the whole layer at x = 20 (0.5 m); unknown 4-cell patch at
  // x = 30..31 (1 m) behind it.
  GridLayer<float> e = floorLayer(80, 100);
  for (int y = 48; y <= 49; ++y) {
    for (int x = 30; x <= 31; ++x) e[CellIndex{x, y}] = kUnknown;
  }
  const GridLayer<std::uint8_t> trav({0, 0}, 80, 100, 1);
  InformationGainField field(params());
  // No wall: all four cells are seen, each with 3 unknown neighbours: 4 * 4/9.
  EXPECT_FLOAT_EQ((field.compute(e, trav)[CellIndex{10, 49}]), 16.f / 9.f);
  for (int y = 0; y < 100; ++y) e[CellIndex{20, y}] = 1.0f;  // 1 m tall wall
  EXPECT_FLOAT_EQ((field.compute(e, trav)[CellIndex{10, 49}]), 0.f);
}

TEST(InformationGainField, LowWallHidesNearFloorButNotFarFloor) {
  // Sensor 0.3 m above the floor, a 0.2 m wall 0.5 m ahead: the line to the floor at 1 m passes
  // below the wall top (slope -0.3 < -0.2), the line to the floor at 1.8 m passes above it
  // (slope -0.167 > -0.2).
  GridLayer<float> e = floorLayer(100, 100);
  for (int y = 0; y < 100; ++y) e[CellIndex{20, y}] = 0.2f;
  const GridLayer<std::uint8_t> trav({0, 0}, 100, 100, 1);
  InformationGainField field(params());
  GridLayer<float> near = e;
  near[CellIndex{30, 50}] = kUnknown;  // 1.0 m
  EXPECT_FLOAT_EQ((field.compute(near, trav)[CellIndex{10, 50}]), 0.f);
  GridLayer<float> far = e;
  far[CellIndex{46, 50}] = kUnknown;  // 1.8 m
  EXPECT_FLOAT_EQ((field.compute(far, trav)[CellIndex{10, 50}]), 1.f / 9.f);
}

TEST(InformationGainField, UnknownCellsAlongTheRayDoNotBlock) {
  GridLayer<float> e = floorLayer(100, 100);
  for (int y = 0; y < 100; ++y) e[CellIndex{60, y}] = kUnknown;  // unknown strip, 0.5 m ahead
  e[CellIndex{70, 50}] = kUnknown;                               // target behind it, 1 m
  const GridLayer<std::uint8_t> trav({0, 0}, 100, 100, 1);
  InformationGainField field(params());
  const float with_target = field.compute(e, trav)[CellIndex{50, 50}];
  e[CellIndex{70, 50}] = 0.f;
  const float without_target = field.compute(e, trav)[CellIndex{50, 50}];
  EXPECT_NEAR(with_target - without_target, 1.f / 9.f, 1e-5);
}

TEST(InformationGainField, OnFlatFloorGainIsTheDiscSumOfEq7) {
  // Flat floor never occludes and unknown cells never block, so eq. (8) reduces to the sum of
  // eq. (7) over the unknown cells within the sensor range: independent of the ray layout.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridLayer<float> e = floorLayer(120, 110);
  for (auto& v : e.data()) v = u(rng) < 0.3 ? kUnknown : 0.f;
  GridLayer<std::uint8_t> trav({0, 0}, 120, 110, 1);
  InformationGainField field(params());
  for (const CellIndex src : {CellIndex{60, 55}, CellIndex{3, 4}, CellIndex{100, 90}}) {
    if (std::isnan(e[src])) e[src] = 0.f;
    const GridLayer<float>& g2 = field.compute(e, trav);
    const GridLayer<float> info2 = cellInformationLayer(e);
    double expected = 0.0;
    for (int y = 0; y < 110; ++y) {
      for (int x = 0; x < 120; ++x) {
        const double dx = x - src.x, dy = y - src.y;
        if (dx * dx + dy * dy <= 40.0 * 40.0) expected += info2[CellIndex{x, y}];
      }
    }
    EXPECT_NEAR(g2[src], expected, 1e-3) << src.x << "," << src.y;
  }
}

TEST(InformationGainField, NonTraversableAndUnknownSourcesGetZero) {
  GridLayer<float> e = floorLayer(60, 60);
  e[CellIndex{40, 30}] = kUnknown;
  e[CellIndex{31, 30}] = kUnknown;  // source with unknown height
  GridLayer<std::uint8_t> trav({0, 0}, 60, 60, 1);
  trav[CellIndex{30, 30}] = 0;
  InformationGainField field(params());
  const GridLayer<float>& gain = field.compute(e, trav);
  EXPECT_FLOAT_EQ((gain[CellIndex{30, 30}]), 0.f);
  EXPECT_FLOAT_EQ((gain[CellIndex{31, 30}]), 0.f);
  EXPECT_GT((gain[CellIndex{30, 31}]), 0.f);
}

TEST(InformationGainField, IncrementalUpdateEqualsFullRecompute) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int w = 140, h = 100;
  GridLayer<float> e({5, -3}, w, h, kUnknown);
  GridLayer<std::uint8_t> trav({5, -3}, w, h, 0);
  InformationGainField incremental(params());
  InformationGainField full(params());
  incremental.compute(e, trav);
  for (int step = 0; step < 12; ++step) {
    // Reveal a random box: floor with a few boxes 0.5 m tall; floor cells are traversable.
    const int bx = static_cast<int>(u(rng) * (w - 20)), by = static_cast<int>(u(rng) * (h - 20));
    const CellBox box{{5 + bx, -3 + by}, {5 + bx + 19, -3 + by + 14}};
    for (int y = box.min.y; y <= box.max.y; ++y) {
      for (int x = box.min.x; x <= box.max.x; ++x) {
        const bool obstacle = u(rng) < 0.1;
        e[CellIndex{x, y}] = obstacle ? 0.5f : static_cast<float>(0.01 * u(rng));
        trav[CellIndex{x, y}] = obstacle ? 0 : 1;
      }
    }
    const GridLayer<float>& a = incremental.update(e, trav, box);
    const GridLayer<float>& b = full.compute(e, trav);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.data()[i], b.data()[i]) << i;
  }
}

TEST(InformationGainField, RefreshEqualsFullRecomputeAsTheWindowGrows) {
  // A growing, partly re-observed window: each step reveals a box (floor with a few 0.5 m
  // boxes), nudges the floor heights of another box by a millimetre, flips a few traversable
  // flags, and sometimes grows the window; refresh() must equal compute() bit for bit.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  CellIndex origin{5, -3};
  int w = 100, h = 80;
  GridLayer<float> e(origin, w, h, kUnknown);
  GridLayer<std::uint8_t> trav(origin, w, h, 0);
  InformationGainField incremental(params());
  InformationGainField full(params());
  std::size_t skipped = 0;
  for (int step = 0; step < 14; ++step) {
    if (step % 4 == 3) {  // grow by 10 cells left and 7 cells up, keeping every value
      const CellIndex grown{origin.x - 10, origin.y};
      GridLayer<float> e2(grown, w + 10, h + 7, kUnknown);
      GridLayer<std::uint8_t> t2(grown, w + 10, h + 7, 0);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const CellIndex c{origin.x + x, origin.y + y};
          e2[c] = e[c];
          t2[c] = trav[c];
        }
      }
      e = std::move(e2);
      trav = std::move(t2);
      origin = grown;
      w += 10;
      h += 7;
    }
    const int bx = static_cast<int>(u(rng) * (w - 20)), by = static_cast<int>(u(rng) * (h - 15));
    for (int y = by; y < by + 15; ++y) {
      for (int x = bx; x < bx + 20; ++x) {
        const CellIndex c{origin.x + x, origin.y + y};
        const bool obstacle = u(rng) < 0.1;
        e[c] = obstacle ? 0.5f : static_cast<float>(0.01 * u(rng));
        trav[c] = obstacle ? 0 : 1;
      }
    }
    const int nx = static_cast<int>(u(rng) * (w - 10)), ny = static_cast<int>(u(rng) * (h - 10));
    for (int y = ny; y < ny + 10; ++y) {
      for (int x = nx; x < nx + 10; ++x) {
        float& v = e[CellIndex{origin.x + x, origin.y + y}];
        if (!std::isnan(v)) v += 0.001f;
      }
    }
    for (int k = 0; k < 5; ++k) {
      const CellIndex c{origin.x + static_cast<int>(u(rng) * w),
                        origin.y + static_cast<int>(u(rng) * h)};
      trav[c] = trav[c] ? 0 : 1;
    }
    const GridLayer<float>& a = incremental.refresh(e, trav);
    const GridLayer<float>& b = full.compute(e, trav);
    if (step > 0) skipped += full.lastTraversals() - incremental.lastTraversals();
    ASSERT_EQ(a.origin(), b.origin());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(a.data()[i], b.data()[i]) << step << " " << i;
  }
  EXPECT_GT(skipped, 0u);  // some sources were kept, not recomputed
  // A window that lost cells is recomputed in full, and still agrees.
  const GridLayer<float> small(origin, w - 5, h, 0.f);
  const GridLayer<std::uint8_t> small_trav(origin, w - 5, h, 1);
  const GridLayer<float>& a = incremental.refresh(small, small_trav);
  const GridLayer<float>& b = full.compute(small, small_trav);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.data()[i], b.data()[i]) << i;
}

TEST(InformationGainField, GainAtOneCellEqualsTheFieldAndKeepsRefreshExact) {
  const synthetic::InformationGainScene s = synthetic::informationGainArena();
  InformationGainField field(params());
  InformationGainField single(params());
  const GridLayer<float> full = field.compute(s.elevation, s.traversable);
  single.compute(s.elevation, s.traversable);
  std::mt19937 rng(3);
  std::size_t nonzero = 0;
  for (int k = 0; k < 200; ++k) {
    const CellIndex c = full.cellAt(rng() % full.size());
    const float g = single.gainAt(s.elevation, s.traversable, c);
    ASSERT_EQ(g, full[c]) << c.x << " " << c.y;
    nonzero += g > 0.f ? 1 : 0;
  }
  EXPECT_GT(nonzero, 0u);
  EXPECT_EQ(single.gainAt(s.elevation, s.traversable, CellIndex{-100000, 0}), 0.f);
  // gainAt() on other layers, then refresh() on the first ones with a few flags flipped: the
  // padded copies gainAt() replaced must not leak into the field.
  GridLayer<float> other = s.elevation;
  for (float& v : other.data()) v = std::isnan(v) ? 0.f : v + 1.f;
  single.gainAt(other, s.traversable, full.cellAt(full.size() / 2));
  GridLayer<std::uint8_t> trav = s.traversable;
  for (std::size_t i = 0; i < trav.size(); i += 97) trav.data()[i] = trav.data()[i] ? 0 : 1;
  const GridLayer<float>& a = single.refresh(s.elevation, trav);
  const GridLayer<float>& b = field.compute(s.elevation, trav);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.data()[i], b.data()[i]) << i;
}

TEST(InformationGainField, EmptyAndMismatchedLayers) {
  InformationGainField field(params());
  EXPECT_TRUE(field.compute(GridLayer<float>(), GridLayer<std::uint8_t>()).empty());
  EXPECT_THROW(field.compute(GridLayer<float>({0, 0}, 3, 3), GridLayer<std::uint8_t>({0, 0}, 3, 4)),
               std::invalid_argument);
}

TEST(InformationGainParams, ValidationNamesTheField) {
  InformationGainParams p;
  p.sensor_range_m = 0.0;
  EXPECT_NE(p.validate().find("sensor_range_m"), std::string::npos);
  EXPECT_THROW(InformationGainField{p}, std::invalid_argument);
  p = InformationGainParams{};
  p.camera_height_m = std::nan("");
  EXPECT_NE(p.validate().find("camera_height_m"), std::string::npos);
  p = InformationGainParams{};
  p.resolution_m = -1.0;
  EXPECT_NE(p.validate().find("resolution_m"), std::string::npos);
}

TEST(InformationGainField, RayTreeCoversTheWholeSensorDisc) {
  InformationGainField field(params());
  std::size_t disc = 0;
  for (int y = -40; y <= 40; ++y) {
    for (int x = -40; x <= 40; ++x) disc += (x * x + y * y <= 1600 && (x || y)) ? 1 : 0;
  }
  EXPECT_EQ(field.rayTreeSize(), disc);
}

// The field shares one ray tree between all targets of a source; the reference casts one
// digital ray per (source, target) pair. They may differ only where two digital lines to the
// same cell pass different cells beside a blocker: 0.47 % of the total gain on this arena
// (walls, boxes, 60 % explored; measured 2026-12-16), bounded here at 1 %.
TEST(InformationGainField, AgreesWithNaiveEq8RaysWithinOnePercentL1) {
  const synthetic::InformationGainScene s = synthetic::informationGainArena();
  const InformationGainParams p{};
  InformationGainField field{p};
  const GridLayer<float>& fast = field.compute(s.elevation, s.traversable);
  const GridLayer<float> naive = synthetic::naiveInformationGain(s, p);
  ASSERT_EQ(fast.size(), naive.size());
  double total = 0.0, difference = 0.0;
  for (std::size_t i = 0; i < naive.size(); ++i) {
    total += naive.data()[i];
    difference += std::abs(static_cast<double>(naive.data()[i]) - fast.data()[i]);
  }
  ASSERT_GT(total, 1000.0);  // the scene has plenty of visible unknown floor
  EXPECT_LT(difference / total, 0.01);
}

}  // namespace
}  // namespace haptic_exploration
