// The strip writer's spans (renderer/src/strip.hpp) at the edges of their numbers: a blended span
// between two samples that project almost to the same row (dt up to 1e9 rows, as sweep.cpp's
// 1e-9 bound allows) writes the blend's first colour, clamps the next, and has no undefined
// behaviour (the sanitizer build runs this test: before the fix a 32-bit step overflowed there);
// an ordinary blend down a whole column lands on its colours; with n x n samples a pixel is the
// rounded mean of its samples per channel (n = 2 has a path of its own, n = 3 the general one);
// the sky shared by every column (sky_above) reaches the image and the depth image row by row.
#include <gtest/gtest.h>

#include <vector>

#include "strip.hpp"

using namespace voxel;

namespace {

Camera sized(int w, int h) { return Camera{.width = w, .height = h}; }

// One strip's context: a w x h frame with a flat sky of (1, 2, 3).
struct OneStrip {
  Camera camera;
  View view;
  Scene scene;
  Quality quality;
  RenderContext cx;
  Image image;
  OneStrip(int w, int h) : camera(sized(w, h)), view(camera), image(w, h) {
    cx.camera = &camera;
    cx.view = &view;
    cx.scene = &scene;
    cx.quality = &quality;
    cx.sky.assign(h, pack_rgb({1, 2, 3}));
  }
};

TEST(StripWriter, ABlendBetweenTwoAlmostEqualRowsHasNoOverflow) {
  OneStrip s(4, 64);
  StripWriter out(s.cx, s.image, nullptr, 0, 4);
  const Pixel black = pack_rgb({0, 0, 0}), white = pack_rgb({255, 255, 255});
  for (int k = 0; k < 4; ++k) out.sky_rows(k, 0, 64);
  // dt -1e9 and +1e9 a row: steps of 2.5e11 colour units a row (over 2^31 in 16.16).
  out.gradient_span(0, 40, 42, black, white, 0.5, -1e9, 100, 0);
  out.gradient_span(1, 40, 42, black, white, 0.5, 1e9, 100, 0);
  out.gradient_span(2, 0, 64, black, white, 0.0, 1.0 / 64, 100, 0);  // an ordinary blend
  out.finish();
  for (int c = 0; c < 2; ++c) {
    const Rgb first = s.image.at(c, 40);
    EXPECT_EQ(first.r, 128) << "column " << c;  // t0 0.5 between 0 and 255, rounded
    const Rgb second = s.image.at(c, 41);       // one row on: clamped to a colour, not wrapped
    EXPECT_EQ(second.r, c == 0 ? 0 : 255) << "column " << c;
    EXPECT_EQ(s.image.at(c, 39), (Rgb{1, 2, 3})) << "the sky above the span is untouched";
  }
  EXPECT_EQ(s.image.at(2, 0).g, 0);
  EXPECT_EQ(s.image.at(2, 32).g, 128);
  EXPECT_EQ(s.image.at(2, 63).g, 251);
}

TEST(StripWriter, APixelIsTheRoundedMeanOfItsSamples) {
  for (int n : {2, 3}) {
    const int w = 5, h = 7;
    OneStrip s(w, h);
    s.cx.n = n;
    s.cx.sky.assign(std::size_t(h) * n, 0);
    StripWriter out(s.cx, s.image, nullptr, 0, w);
    // Sample (column c, row r): channels from a hash, so that the sums of a pixel's samples take
    // every remainder mod n^2 (every rounding case).
    auto sample = [](int c, int r, int ch) {
      std::uint32_t v = std::uint32_t(c * 1000003 + r * 7919 + ch * 104729);
      v ^= v >> 13;
      v *= 0x5bd1e995u;
      v ^= v >> 15;
      return std::uint8_t(v);
    };
    for (int c = 0; c < w * n; ++c)
      for (int r = h * n - 1; r >= 0; --r)  // upwards, as the sweep draws (a span's block store covers rows above)
        out.span(c, r, r + 1, pack_rgb({sample(c, r, 0), sample(c, r, 1), sample(c, r, 2)}), 1.0);
    out.finish();
    for (int x = 0; x < w; ++x)
      for (int y = 0; y < h; ++y) {
        int sum[3] = {0, 0, 0};
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b)
            for (int ch = 0; ch < 3; ++ch) sum[ch] += sample(x * n + a, y * n + b, ch);
        const Rgb want{std::uint8_t((sum[0] + n * n / 2) / (n * n)), std::uint8_t((sum[1] + n * n / 2) / (n * n)),
                       std::uint8_t((sum[2] + n * n / 2) / (n * n))};
        EXPECT_EQ(s.image.at(x, y), want) << "n " << n << " pixel " << x << ", " << y;
      }
  }
}

TEST(StripWriter, TheSkyAboveEveryColumnIsWrittenRowByRow) {
  for (int n : {1, 2}) {
    const int w = 21, h = 9;  // 21 columns: one 16-pixel run of the fill and a tail
    OneStrip s(w, h);
    s.cx.n = n;
    s.cx.sky.clear();
    for (int r = 0; r < h * n; ++r) s.cx.sky.push_back(pack_rgb({std::uint8_t(10 + r), 20, 30}));
    DepthImage depth(w, h);
    StripWriter out(s.cx, s.image, &depth, 0, w);
    const Pixel ground = pack_rgb({200, 100, 50});
    const int clear = 3 * n;  // every column's terrain starts 3 pixels down
    for (int c = 0; c < w * n; ++c) out.span(c, clear + (c / n % 2) * n, h * n, ground, 5.0);
    const int shared = out.sky_above(clear);
    EXPECT_EQ(shared, n == 1 ? clear : 0) << "supersampled strips keep their sky in the samples";
    for (int c = 0; c < w * n; ++c) out.sky_rows(c, shared, clear + (c / n % 2) * n);
    out.finish();
    for (int x = 0; x < w; ++x)
      for (int y = 0; y < h; ++y) {
        const bool sky = y < 3 + x % 2;
        const std::uint8_t sky_r = std::uint8_t(10 + (n == 1 ? y : (2 * y + 2 * y + 1 + 1) / 2));
        const Rgb want = sky ? Rgb{sky_r, 20, 30} : Rgb{200, 100, 50};
        EXPECT_EQ(s.image.at(x, y), want) << "n " << n << " pixel " << x << ", " << y;
        EXPECT_EQ(depth.depth[std::size_t(y) * w + x], sky ? INFINITY : 5.0f)
            << "n " << n << " pixel " << x << ", " << y;
      }
  }
}

}  // namespace
