// The frame's one transpose (renderer/src/transpose.cpp): the SSSE3 path writes the same bytes as
// the portable one for every strip width and height, and never a byte outside the strip's own
// pixels (a neighbouring strip is written by another thread at the same time).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "transpose.hpp"

using namespace voxel;

namespace {

struct Case {
  std::vector<std::uint8_t> image;
  int columns, h, x0, width;
};

// A strip of `columns` x `h` random words into an image `width` pixels wide at column x0; the image
// starts filled with a marker so that any byte outside the strip shows.
Case run(bool portable, int columns, int h, std::uint32_t seed) {
  const int x0 = 3, width = columns + 7;
  const std::size_t rows = std::size_t(h) + 5;  // the strip buffer may be taller than the image
  std::vector<Pixel> px(rows * columns);
  std::mt19937 rng(seed);
  for (Pixel& p : px) p = rng();
  Case c{std::vector<std::uint8_t>(std::size_t(width) * h * 3, 0xA5), columns, h, x0, width};
  std::uint8_t* out = c.image.data() + std::size_t(x0) * 3;
  if (portable)
    transpose_to_rgb_portable(px.data(), rows, columns, h, out, std::size_t(width) * 3);
  else
    transpose_to_rgb(px.data(), rows, columns, h, out, std::size_t(width) * 3);
  // Every pixel of the strip is its word's R, G, B.
  for (int r = 0; r < h; ++r)
    for (int k = 0; k < columns; ++k) {
      const Pixel p = px[std::size_t(k) * rows + r];
      const std::uint8_t* o = c.image.data() + (std::size_t(r) * width + x0 + k) * 3;
      EXPECT_EQ(o[0], p & 255);
      EXPECT_EQ(o[1], p >> 8 & 255);
      EXPECT_EQ(o[2], p >> 16 & 255);
      if (testing::Test::HasFailure()) return c;
    }
  return c;
}

TEST(Transpose, EveryWidthAndHeightWritesExactlyTheStrip) {
  for (int columns = 1; columns <= 70; ++columns)
    for (int h : {1, 2, 3, 4, 5, 7, 8, 13, 16, 33}) {
      SCOPED_TRACE("columns " + std::to_string(columns) + " h " + std::to_string(h));
      const Case fast = run(false, columns, h, columns * 100 + h);
      const Case portable = run(true, columns, h, columns * 100 + h);
      ASSERT_FALSE(HasFailure());
      EXPECT_EQ(fast.image, portable.image);
      // Outside the strip: the marker, untouched.
      for (int r = 0; r < h; ++r)
        for (int x = 0; x < fast.width; ++x) {
          if (x >= fast.x0 && x < fast.x0 + columns) continue;
          for (int b = 0; b < 3; ++b)
            ASSERT_EQ(fast.image[(std::size_t(r) * fast.width + x) * 3 + b], 0xA5) << "row " << r << " x " << x;
        }
    }
}

}  // namespace
