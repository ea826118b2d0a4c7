// The one 2 x 2 pyramid rule (voxel/render/pyramid_rule.hpp) as both writers apply it: the
// in-memory map-pair pyramid keeps rounded means of every child, odd edges included.
#include "ingest_test_support.hpp"
#include "voxel/render/map_pair.hpp"

namespace {

TEST(PyramidRule, MemoryPyramidIsTheRoundedMeanOfTheExistingChildrenAtOddEdges) {
  const int w = 17, h = 9;  // odd: 2 x 1, 1 x 2 and 1 x 1 blocks at the edges (>= 8: a level 1 exists)
  std::vector<std::uint16_t> codes(w * h);
  std::vector<voxel::Rgb> colors(w * h);
  for (int k = 0; k < w * h; ++k) {
    codes[k] = std::uint16_t(1000 + 37 * k % 101);
    colors[k] = {std::uint8_t(11 * k % 256), std::uint8_t(7 * k % 256), std::uint8_t(k % 200)};
  }
  auto t = voxel::make_memory_terrain(w, h, codes, colors, 1.0, 0.0, false);
  ASSERT_GE(t->info().levels, 2);
  auto coarse = t->tile(1, 0, 0);
  ASSERT_EQ(coarse->w, 9);
  ASSERT_EQ(coarse->h, 5);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 9; ++i) {
      unsigned sum = 0, red = 0, n = 0;
      for (int fj = 2 * j; fj < std::min(h, 2 * j + 2); ++fj)
        for (int fi = 2 * i; fi < std::min(w, 2 * i + 2); ++fi) {
          sum += codes[fj * w + fi];
          red += colors[fj * w + fi].r;
          ++n;
        }
      EXPECT_EQ(coarse->code[j * 9 + i], (sum + n / 2) / n) << i << "," << j;
      EXPECT_EQ(coarse->color[j * 9 + i].r, (red + n / 2) / n) << i << "," << j;
    }
}

}  // namespace
