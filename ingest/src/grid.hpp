#pragma once
// In-memory rasters of the ingest pipeline. Row-major, row 0 at the top (north for north-up grids).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace voxel::ingest_detail {

// A north-up grid: geotransform [x0, dx, 0, y0, 0, dy] (dy < 0 for north-up) in CRS units.
struct Grid {
  int width = 0, height = 0;
  std::array<double, 6> gt{0, 1, 0, 0, 0, -1};
  std::string wkt;          // empty for a local (ungeoreferenced) grid
  int epsg = 0;             // 0 when unknown
  int horizontal_epsg = 0;  // a compound CRS's parts (0 when not compound or no code)
  int vertical_epsg = 0;
  std::array<double, 2> cell_m{1, 1};  // cell size in metres, x (east) and y (south), both > 0
  std::size_t samples() const { return std::size_t(width) * std::size_t(height); }
};

template <class T>
struct Raster {
  int width = 0, height = 0;
  std::vector<T> v;
  Raster() = default;
  Raster(int w, int h, T fill = T{}) : width(w), height(h), v(std::size_t(w) * std::size_t(h), fill) {}
  T& at(int c, int r) { return v[std::size_t(r) * width + c]; }
  const T& at(int c, int r) const { return v[std::size_t(r) * width + c]; }
};

struct RgbRaster {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per sample
  RgbRaster() = default;
  RgbRaster(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0) {}
  std::uint8_t* px(int c, int r) { return rgb.data() + (std::size_t(r) * width + c) * 3; }
  const std::uint8_t* px(int c, int r) const { return rgb.data() + (std::size_t(r) * width + c) * 3; }
};

}  // namespace voxel::ingest_detail
