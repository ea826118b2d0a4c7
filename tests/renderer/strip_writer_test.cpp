// The strip writer's spans (renderer/src/strip.hpp) at the edges of their numbers: a blended span
// between two samples that project almost to the same row (dt up to 1e9 rows, as sweep.cpp's
// 1e-9 bound allows) writes the blend's first colour, clamps the next, and has no undefined
// behaviour (the sanitizer build runs this test: before the fix a 32-bit step overflowed there);
// an ordinary blend down a whole column lands on its colours.
#include <gtest/gtest.h>

#include <vector>

#include "strip.hpp"

using namespace voxel;

namespace {

Camera sized(int w, int h) {
  Camera c;
  c.width = w;
  c.height = h;
  return c;
}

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
  for (int k = 0; k < 4; ++k) out.sky_rows(k, 64);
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

}  // namespace
