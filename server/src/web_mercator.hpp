#pragma once
// Web Mercator (EPSG:3857) and the XYZ tile grid of web maps (OSM/Google numbering, 256 px tiles).
// Spherical Mercator on R = 6378137 m: mx = R lon, my = R ln(tan(pi/4 + lat/2)), lon/lat in radians
// here, degrees in the API. The world is the square [-pi R, pi R]^2 (lat within +-kMaxLatitude);
// at zoom z it is 2^z x 2^z tiles, x from the antimeridian eastwards, y from the north downwards.
// Tile (z, x, y) covers mercator [west, east) x (south, north]: x/2^z of the width from the west.
#include <array>

namespace voxel::server {

constexpr double kEarthRadiusMercator = 6378137.0;         // metres (EPSG:3857's sphere)
constexpr double kMercatorHalfWorld = 20037508.342789244;  // pi R, metres
constexpr double kMaxLatitude = 85.05112877980659;         // degrees: my = +-pi R there
constexpr int kTilePixels = 256;                           // pixels per tile side
constexpr int kMaxTileZoom = 24;                           // the deepest zoom the server names

struct MercatorBox {
  double west = 0, south = 0, east = 0, north = 0;  // metres of EPSG:3857
};

struct LonLatBox {
  double west = 0, south = 0, east = 0, north = 0;  // degrees
};

// lon in degrees (any finite value; not wrapped), lat clamped to [-kMaxLatitude, kMaxLatitude].
std::array<double, 2> lonlat_to_mercator(double lon, double lat);
std::array<double, 2> mercator_to_lonlat(double mx, double my);

// The box of tile (z, x, y); z in [0, kMaxTileZoom], x and y in [0, 2^z).
MercatorBox tile_box(int z, int x, int y);
// Fractional tile coordinates of a point at zoom z (x grows east, y south; tile (x, y) holds
// [x, x + 1) x [y, y + 1)). Lat clamped as in lonlat_to_mercator.
std::array<double, 2> lonlat_to_tile(double lon, double lat, int z);

// The tiles [x0, x1] x [y0, y1] at zoom z that meet a lon/lat box (west <= east, no antimeridian
// crossing), clamped to the world.
struct TileRange {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};
TileRange tiles_covering(const LonLatBox& box, int z);

// Ground metres per tile pixel at zoom z and latitude lat (degrees): 2 pi R cos(lat) / (256 2^z).
double ground_metres_per_pixel(int z, double lat);
// The least zoom in [0, kMaxTileZoom] whose pixels are no larger than `cell_m` metres on the
// ground at `lat` (the zoom that shows every sample): ceil(log2(2 pi R cos(lat) / (256 cell_m))).
int zoom_for_cell_size(double cell_m, double lat);
// The greatest zoom in [0, kMaxTileZoom] at which a span of `extent_m` ground metres at `lat`
// still fits in one tile (256 pixels): floor(log2(2 pi R cos(lat) / extent_m)).
int zoom_for_extent(double extent_m, double lat);

}  // namespace voxel::server
