#pragma once
// Holds a view of the generated hills (generated_dataset.hpp) with a sea level against the same
// view without: water (a shade of FF00FF) exactly where the dry view shows terrain below the sea.
// The dry terrain's colour gives its height (red = 40 + metres, green = red + 50), judged only where
// the 4 neighbours see the same smooth slope (within 3 m: no silhouette mixing near and far terrain
// in one pixel). `exact` (the reference) also requires terrain above the sea to be unchanged; the
// presets' columns show their top colour on their faces, and a nearer sample raised to the sea
// level covers more of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <utility>

#include "voxel/core/image.hpp"

namespace voxel::test {

// A shade of the water colour FF00FF (darker with depth): red = blue, no green.
inline bool water_hued(const std::uint8_t* p) { return p[1] <= 8 && p[0] >= 90 && std::abs(p[0] - p[2]) <= 2; }
// The hills' terrain colours (never the sky gradient's).
inline bool hills_terrain(const std::uint8_t* p) { return p[1] - p[0] == 50; }

struct FloodCounts {
  int below = 0, above = 0, unchanged_other = 0;  // terrain below / above the sea; sky etc. untouched
};

// Checks every pixel (gtest failures name it) with a margin of 4 m around the sea level.
inline FloodCounts check_flooding(const Image& dry, const Image& wet, double sea_m, bool exact) {
  FloodCounts n;
  EXPECT_EQ(dry.rgb.size(), wet.rgb.size());
  if (dry.rgb.size() != wet.rgb.size()) return n;
  for (int y = 0; y < dry.height; ++y)
    for (int x = 0; x < dry.width; ++x) {
      const std::uint8_t *d = dry.pixel(x, y), *w = wet.pixel(x, y);
      const bool same = std::equal(d, d + 3, w);
      if (!hills_terrain(d)) {
        // Sky (beyond the map's edge the sea goes on below the horizon) or a pixel mixing sky and
        // terrain: unchanged, or part of it turned to water (less green).
        EXPECT_TRUE(same || w[1] < d[1]) << x << "," << y;
        n.unchanged_other += same;
        continue;
      }
      const double metres = d[0] - 40.0;
      bool smooth = x > 0 && y > 0 && x + 1 < dry.width && y + 1 < dry.height;
      for (auto [dx, dy] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        if (!smooth) break;
        const std::uint8_t* q = dry.pixel(x + dx, y + dy);
        smooth = hills_terrain(q) && std::abs(q[0] - d[0]) <= 3;
      }
      if (!smooth) continue;
      if (metres < sea_m - 4) {
        EXPECT_TRUE(water_hued(w)) << x << "," << y << ": terrain at " << metres << " m is not under water";
        ++n.below;
      } else if (metres > sea_m + 4) {
        if (exact) {
          EXPECT_TRUE(same) << x << "," << y << ": terrain at " << metres << " m changed";
        }
        ++n.above;
      }
    }
  return n;
}

}  // namespace voxel::test
