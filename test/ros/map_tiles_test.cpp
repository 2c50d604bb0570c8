#include "map_tiles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace haptic_exploration::nodes {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(TileIndexing, FloorDivisionPutsNegativeCellsInTheTileBelow) {
  EXPECT_EQ(floorDiv(-3, 8), -1);
  EXPECT_EQ(floorDiv(-8, 8), -1);
  EXPECT_EQ(floorDiv(-9, 8), -2);
  EXPECT_EQ(floorDiv(7, 8), 0);
  EXPECT_EQ(tileOrigin(CellIndex{-3, 17}, 8), (CellIndex{-8, 16}));
}

TEST(TileIndexing, TilesInBoxCoverTheBoxOnce) {
  const auto tiles = tilesInBox(CellIndex{-1, 0}, CellIndex{8, 7}, 8);
  ASSERT_EQ(tiles.size(), 3u);  // x tiles -8, 0, 8; one row
  EXPECT_EQ(tiles[0], (CellIndex{-8, 0}));
  EXPECT_EQ(tiles[2], (CellIndex{8, 0}));
  EXPECT_TRUE(tilesInBox(CellIndex{1, 1}, CellIndex{0, 0}, 8).empty());
  const auto [lo, hi] = tileAlignedBox(CellIndex{-1, 3}, CellIndex{8, 5}, 8);
  EXPECT_EQ(lo, (CellIndex{-8, 0}));
  EXPECT_EQ(hi, (CellIndex{15, 7}));
}

TEST(TileEncoderAndMirror, DenseLayersRoundTripThroughTiles) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> h(0.0f, 0.5f);
  GridLayer<float> elevation(CellIndex{-5, -3}, 13, 9, kNaN);
  GridLayer<Rgb8> colors(CellIndex{-5, -3}, 13, 9);
  GridLayer<std::int8_t> p_geom(CellIndex{-5, -3}, 13, 9, -1);
  for (std::size_t i = 0; i < elevation.size(); i += 2) {
    elevation.data()[i] = h(rng);
    colors.data()[i] = Rgb8{static_cast<std::uint8_t>(i), 7, 200};
    p_geom.data()[i] = static_cast<std::int8_t>(i % 4 == 0);
  }
  TileEncoder encoder(4);
  encoder.floatLayer(&ElevationTile::elevation_m, &elevation)
      .colorLayer(&colors)
      .geomLayer(&ElevationTile::p_geom, &p_geom);
  ElevationMapUpdate update;
  update.resolution_m = 0.05;
  update.tile_size = 4;
  update.full = true;
  for (CellIndex origin : tilesInBox(CellIndex{-5, -3}, CellIndex{7, 5}, 4)) {
    update.tiles.push_back(encoder.encode(origin));
  }
  EXPECT_TRUE(update.tiles.front().haptic_force_n.empty());  // layers not set are not sent
  TileMirror mirror;
  EXPECT_EQ(mirror.apply(update), TileMirror::Applied::kFullReset);
  for (int y = -3; y <= 5; ++y) {
    for (int x = -5; x <= 7; ++x) {
      const CellIndex c{x, y};
      const float expected = elevation[c];
      const float got = mirror.value(c, &ElevationTile::elevation_m);
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(got));
        EXPECT_TRUE(std::isnan(mirror.value(c, &ElevationTile::p_geom)));
      } else {
        EXPECT_EQ(got, expected);
        EXPECT_EQ(mirror.value(c, &ElevationTile::p_geom), static_cast<float>(p_geom[c]));
        Rgb8 rgb;
        ASSERT_TRUE(mirror.color(c, rgb));
        EXPECT_EQ(rgb, colors[c]);
      }
    }
  }
  EXPECT_TRUE(std::isnan(mirror.value(CellIndex{100, 100}, &ElevationTile::elevation_m)));
  const GridLayer<float> dense =
      mirror.layer(&ElevationTile::elevation_m, CellIndex{-5, -3}, CellIndex{7, 5});
  const CellIndex corner{-5, -3};
  EXPECT_EQ(dense[corner], elevation[corner]);
  CellIndex min, max;
  ASSERT_TRUE(mirror.bounds(min, max));
  EXPECT_EQ(min, (CellIndex{-8, -4}));
  EXPECT_EQ(max, (CellIndex{7, 7}));
}

ElevationMapUpdate singleTile(std::uint32_t sequence, bool full, int x0, float value) {
  ElevationMapUpdate update;
  update.tile_size = 2;
  update.resolution_m = 0.05;
  update.sequence = sequence;
  update.full = full;
  ElevationTile tile;
  tile.x0 = x0;
  tile.size = 2;
  tile.haptic_force_n.assign(4, value);
  update.tiles.push_back(tile);
  return update;
}

TEST(TileMirror, ChangedTilesReplaceOldOnesAndFullUpdatesDropTheRest) {
  TileMirror mirror;
  mirror.apply(singleTile(0, false, 0, 1.0f));
  EXPECT_EQ(mirror.apply(singleTile(1, false, 2, 2.0f)), TileMirror::Applied::kApplied);
  EXPECT_EQ(mirror.tileCount(), 2u);
  mirror.apply(singleTile(2, false, 0, 3.0f));
  EXPECT_EQ(mirror.value(CellIndex{1, 1}, &ElevationTile::haptic_force_n), 3.0f);
  EXPECT_EQ(mirror.apply(singleTile(7, false, 4, 4.0f)), TileMirror::Applied::kGapBefore);
  EXPECT_EQ(mirror.apply(singleTile(8, true, 6, 5.0f)), TileMirror::Applied::kFullReset);
  EXPECT_EQ(mirror.tileCount(), 1u);
  EXPECT_TRUE(std::isnan(mirror.value(CellIndex{0, 0}, &ElevationTile::haptic_force_n)));
}

TEST(TileMirror, MalformedTileIsRefused) {
  auto update = singleTile(0, false, 0, 1.0f);
  update.tiles[0].haptic_force_n.pop_back();
  TileMirror mirror;
  EXPECT_THROW(mirror.apply(update), std::invalid_argument);
  EXPECT_TRUE(mirror.empty());
  update = singleTile(0, false, 0, 1.0f);
  update.tiles[0].rgb.assign(5, 0);
  EXPECT_THROW(mirror.apply(update), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration::nodes

namespace haptic_exploration::nodes {
namespace {

TEST(TileTolerance, NoiseBelowTheToleranceIsNotAChangeButNewDataIs) {
  ElevationTile a;
  a.size = 2;
  a.elevation_m = {0.10f, 0.20f, kNaN, 0.40f};
  a.p_geom = {1.0f, 1.0f, kNaN, 0.0f};
  a.rgb.assign(12, 100);
  ElevationTile b = a;
  b.elevation_m[0] += 0.004f;  // stereo noise
  b.rgb[5] = 104;
  EXPECT_FALSE(significantlyDifferent(a, b));
  b.elevation_m[1] += 0.02f;  // a real change
  EXPECT_TRUE(significantlyDifferent(a, b));
  b = a;
  b.elevation_m[2] = 0.3f;  // a newly observed cell
  EXPECT_TRUE(significantlyDifferent(a, b));
  b = a;
  b.p_geom[0] = 0.0f;  // became an apparent obstacle
  EXPECT_TRUE(significantlyDifferent(a, b));
  b = a;
  b.haptic_force_n.assign(4, 1.0f);  // a layer appears
  EXPECT_TRUE(significantlyDifferent(a, b));
  b = a;
  b.rgb[0] = 120;
  EXPECT_TRUE(significantlyDifferent(a, b));
}

TEST(TileEncoder, SparseCellLayerReadsEachCellOfTheTileOnce) {
  // A sparse source with values at (-1, 2) and (2, 3) only: the tile at origin (-4, 0) of size 4
  // holds the first at row 2, column 3; the second is in the next tile.
  auto value = [](CellIndex c) {
    if (c == CellIndex{-1, 2}) return 1.5f;
    if (c == CellIndex{2, 3}) return 2.5f;
    return std::numeric_limits<float>::quiet_NaN();
  };
  TileEncoder encoder(4);
  encoder.cellLayer(&ElevationTile::haptic_force_n, value);
  const ElevationTile tile = encoder.encode(CellIndex{-4, 0});
  ASSERT_EQ(tile.haptic_force_n.size(), 16u);
  for (std::size_t i = 0; i < 16; ++i) {
    if (i == 2 * 4 + 3) {
      EXPECT_EQ(tile.haptic_force_n[i], 1.5f);
    } else {
      EXPECT_TRUE(std::isnan(tile.haptic_force_n[i])) << i;
    }
  }
  EXPECT_TRUE(tile.elevation_m.empty());  // layers not asked for stay empty
  EXPECT_EQ(encoder.encode(CellIndex{0, 0}).haptic_force_n[3 * 4 + 2], 2.5f);
}

}  // namespace
}  // namespace haptic_exploration::nodes
