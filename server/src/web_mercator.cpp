// Web Mercator and XYZ tile math (see web_mercator.hpp).
#include "web_mercator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace voxel::server {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

double world_metres(int z) { return 2 * kMercatorHalfWorld / std::ldexp(1.0, z); }  // one tile's side

}  // namespace

std::array<double, 2> lonlat_to_mercator(double lon, double lat) {
  const double phi = std::clamp(lat, -kMaxLatitude, kMaxLatitude) * kDeg;
  return {kEarthRadiusMercator * lon * kDeg, kEarthRadiusMercator * std::log(std::tan(std::numbers::pi / 4 + phi / 2))};
}

std::array<double, 2> mercator_to_lonlat(double mx, double my) {
  return {mx / kEarthRadiusMercator / kDeg,
          (2 * std::atan(std::exp(my / kEarthRadiusMercator)) - std::numbers::pi / 2) / kDeg};
}

MercatorBox tile_box(int z, int x, int y) {
  const double side = world_metres(z);
  const double west = -kMercatorHalfWorld + x * side, north = kMercatorHalfWorld - y * side;
  return {west, north - side, west + side, north};
}

std::array<double, 2> lonlat_to_tile(double lon, double lat, int z) {
  const auto m = lonlat_to_mercator(lon, lat);
  const double side = world_metres(z);
  return {(m[0] + kMercatorHalfWorld) / side, (kMercatorHalfWorld - m[1]) / side};
}

TileRange tiles_covering(const LonLatBox& box, int z) {
  const int last = (1 << z) - 1;
  const auto nw = lonlat_to_tile(box.west, box.north, z), se = lonlat_to_tile(box.east, box.south, z);
  // A box edge on a tile edge (within 1e-9 tile, the round trip through degrees) belongs to the
  // tile after it when it starts the box and to the tile before it when it ends the box.
  auto index = [last](double t) { return std::clamp(int(std::floor(t + 1e-9)), 0, last); };
  auto index_end = [last](double t) { return std::clamp(int(std::ceil(t - 1e-9)) - 1, 0, last); };
  return {index(nw[0]), index(nw[1]), std::max(index(nw[0]), index_end(se[0])),
          std::max(index(nw[1]), index_end(se[1]))};
}

double ground_metres_per_pixel(int z, double lat) {
  return world_metres(z) * std::cos(std::clamp(lat, -kMaxLatitude, kMaxLatitude) * kDeg) / kTilePixels;
}

int zoom_for_cell_size(double cell_m, double lat) {
  const double z = std::ceil(std::log2(ground_metres_per_pixel(0, lat) / cell_m) - 1e-9);
  return std::isfinite(z) ? int(std::clamp(z, 0.0, double(kMaxTileZoom))) : kMaxTileZoom;
}

int zoom_for_extent(double extent_m, double lat) {
  const double z = std::floor(std::log2(ground_metres_per_pixel(0, lat) * kTilePixels / extent_m) + 1e-9);
  return std::isfinite(z) ? int(std::clamp(z, 0.0, double(kMaxTileZoom))) : kMaxTileZoom;
}

}  // namespace voxel::server
