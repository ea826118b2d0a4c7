#pragma once
// Terrains built in memory for tests, and the shared data's Comanche maps (skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "voxel/render/map_pair.hpp"

namespace voxel::test {

inline constexpr Rgb kGround{40, 160, 40}, kWall{200, 30, 30}, kSky{10, 20, 250};

// A flat map of one height (metres = code, scale 1) and one colour.
inline std::shared_ptr<Terrain> flat_terrain(int w, int h, std::uint16_t code, bool periodic, Rgb color = kGround) {
  return make_memory_terrain(w, h, std::vector<std::uint16_t>(std::size_t(w) * h, code),
                             std::vector<Rgb>(std::size_t(w) * h, color), 1.0, 0.0, periodic, "flat");
}

// Flat ground (height 0) with a wall of `wall_code` over rows [row0, row0 + thickness), all columns.
inline std::shared_ptr<Terrain> wall_terrain(int w, int h, int row0, int thickness, std::uint16_t wall_code) {
  std::vector<std::uint16_t> codes(std::size_t(w) * h, 0);
  std::vector<Rgb> colors(codes.size(), kGround);
  for (int j = row0; j < row0 + thickness; ++j)
    for (int i = 0; i < w; ++i) {
      codes[std::size_t(j) * w + i] = wall_code;
      colors[std::size_t(j) * w + i] = kWall;
    }
  return make_memory_terrain(w, h, std::move(codes), std::move(colors), 1.0, 0.0, false, "wall");
}

// The rolling hills of the renderer tests: heights 5-75 m at sample (i, j), periodic with period
// `side` samples in both directions (3 and 2 waves across, and 7 along the diagonal).
inline double rolling_hill_m(std::int64_t i, std::int64_t j, int side) {
  const double k = 2 * std::numbers::pi / side;
  return 40 + 25 * std::sin(3 * k * i) * std::cos(2 * k * j) + 10 * std::sin(7 * k * (i + j));
}

// Rolling hills with a colour that follows height: something with texture and relief; periodic
// unless asked for a bounded map.
inline std::shared_ptr<Terrain> hills_terrain(int n = 256, bool periodic = true) {
  std::vector<std::uint16_t> codes(std::size_t(n) * n);
  std::vector<Rgb> colors(codes.size());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double z = rolling_hill_m(i, j, n);
      codes[std::size_t(j) * n + i] = std::uint16_t(std::lround(z * 256));
      colors[std::size_t(j) * n + i] = {std::uint8_t(60 + 2 * z), std::uint8_t(100 + (i * 7) % 90),
                                        std::uint8_t(40 + (j * 5) % 70)};
    }
  return make_memory_terrain(n, n, std::move(codes), std::move(colors), 1.0 / 256, 0.0, periodic, "hills");
}

inline std::string shared_data(const std::string& relative) { return std::string(VOXEL_SHARED_DATA) + "/" + relative; }

// The Comanche pair C<color>/D<height> from ../shared/data/comanche, or a skip.
#define VOXEL_REQUIRE_COMANCHE(color, height)                                                            \
  do {                                                                                                   \
    if (!std::filesystem::exists(::voxel::test::shared_data("comanche/" color)) ||                       \
        !std::filesystem::exists(::voxel::test::shared_data("comanche/" height)))                        \
      GTEST_SKIP() << "shared data " << ::voxel::test::shared_data("comanche") << " is absent: skipped"; \
  } while (0)

inline std::shared_ptr<Terrain> comanche(const std::string& color, const std::string& height) {
  return open_map_pair(shared_data("comanche/" + color), shared_data("comanche/" + height));
}

}  // namespace voxel::test
