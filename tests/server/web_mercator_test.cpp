// The XYZ tile math (server/src/web_mercator.hpp) against known values: OSM's tile numbers,
// EPSG:3857's extent and the zoom-0 resolution of 156543.03392804097 m a pixel at the equator.
#include "web_mercator.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace voxel::server;

TEST(TileMath, WorldExtentIsPiTimesTheSphereRadius) {
  const MercatorBox world = tile_box(0, 0, 0);
  EXPECT_DOUBLE_EQ(world.west, -20037508.342789244);
  EXPECT_DOUBLE_EQ(world.east, 20037508.342789244);
  EXPECT_DOUBLE_EQ(world.north, 20037508.342789244);
  EXPECT_DOUBLE_EQ(world.south, -20037508.342789244);
  const auto corner = lonlat_to_mercator(180, kMaxLatitude);
  EXPECT_NEAR(corner[0], kMercatorHalfWorld, 1e-6);
  EXPECT_NEAR(corner[1], kMercatorHalfWorld, 1e-6);
}

TEST(TileMath, BerlinIsTile550_335AtZoom10) {
  // OSM: https://tile.openstreetmap.org/10/550/335.png holds Berlin (13.405 E, 52.52 N).
  const auto t = lonlat_to_tile(13.405, 52.52, 10);
  EXPECT_NEAR(t[0], 550.12978, 1e-5);
  EXPECT_NEAR(t[1], 335.82608, 1e-5);
  const LonLatBox point{13.405, 52.52, 13.405, 52.52};
  const TileRange r = tiles_covering(point, 10);
  EXPECT_EQ(r.x0, 550);
  EXPECT_EQ(r.x1, 550);
  EXPECT_EQ(r.y0, 335);
  EXPECT_EQ(r.y1, 335);
}

TEST(TileMath, NullIslandIsTheCornerOfFourTiles) {
  const auto t = lonlat_to_tile(0, 0, 1);
  EXPECT_DOUBLE_EQ(t[0], 1);
  EXPECT_NEAR(t[1], 1, 1e-15);
  const MercatorBox b = tile_box(1, 1, 1);  // south-east quarter
  EXPECT_DOUBLE_EQ(b.west, 0);
  EXPECT_DOUBLE_EQ(b.north, 0);
}

TEST(TileMath, MercatorRoundTripsAndClampsLatitude) {
  for (double lat : {-85.0, -45.5, 0.0, 12.25, 60.0, 85.0})
    for (double lon : {-179.9, -15.0, 0.0, 100.0}) {
      const auto m = lonlat_to_mercator(lon, lat);
      const auto ll = mercator_to_lonlat(m[0], m[1]);
      EXPECT_NEAR(ll[0], lon, 1e-12);
      EXPECT_NEAR(ll[1], lat, 1e-12);
    }
  EXPECT_DOUBLE_EQ(lonlat_to_mercator(0, 90)[1], lonlat_to_mercator(0, kMaxLatitude)[1]);
  EXPECT_DOUBLE_EQ(lonlat_to_mercator(0, -90)[1], lonlat_to_mercator(0, -kMaxLatitude)[1]);
}

TEST(TileMath, BoxOnTileEdgesCoversOnlyTheTilesInside) {
  // The box of tile 2/1/1 exactly: its edges must not pull in the neighbours.
  const MercatorBox b = tile_box(2, 1, 1);
  const auto nw = mercator_to_lonlat(b.west, b.north), se = mercator_to_lonlat(b.east, b.south);
  const TileRange r = tiles_covering({nw[0], se[1], se[0], nw[1]}, 2);
  EXPECT_EQ(r.x0, 1);
  EXPECT_EQ(r.x1, 1);
  EXPECT_EQ(r.y0, 1);
  EXPECT_EQ(r.y1, 1);
  const TileRange world = tiles_covering({-180, -kMaxLatitude, 180, kMaxLatitude}, 3);
  EXPECT_EQ(world.x0, 0);
  EXPECT_EQ(world.x1, 7);
  EXPECT_EQ(world.y0, 0);
  EXPECT_EQ(world.y1, 7);
}

TEST(TileMath, ResolutionAndZoomsFromCellSize) {
  EXPECT_NEAR(ground_metres_per_pixel(0, 0), 156543.03392804097, 1e-8);
  EXPECT_NEAR(ground_metres_per_pixel(12, 60), 156543.03392804097 / 4096 / 2, 1e-8);
  // 30 m cells at the equator: zoom 12 has 38.2 m pixels, zoom 13 19.1 m: 13 shows every cell.
  EXPECT_EQ(zoom_for_cell_size(30, 0), 13);
  EXPECT_EQ(zoom_for_cell_size(30, 60), 12);  // pixels are half as large on the ground at 60 degrees
  EXPECT_EQ(zoom_for_cell_size(1e9, 0), 0);
  EXPECT_EQ(zoom_for_cell_size(1e-9, 0), kMaxTileZoom);
  // 9 km at 60 N: a zoom-11 tile spans 9.78 km on the ground there, zoom 12 4.89 km.
  EXPECT_EQ(zoom_for_extent(9000, 60), 11);
  EXPECT_EQ(zoom_for_extent(4e7, 0), 0);
}
