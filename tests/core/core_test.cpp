// voxel/core: the one hex colour parser (server `sky`/`water`, `voxel render --sky/--water`) and
// writer (a still's pose, the parameter table), the one number formatting of error messages, and
// the degree conversions from std::numbers::pi.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "voxel/core/angles.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/core/rgb_hex.hpp"

using namespace voxel;

TEST(RgbHex, ReadsSixHexDigitsWithAnOptionalHash) {
  EXPECT_EQ(parse_rgb_hex("1E5082"), (Rgb{0x1E, 0x50, 0x82}));
  EXPECT_EQ(parse_rgb_hex("#ff00Aa"), (Rgb{0xFF, 0x00, 0xAA}));
  EXPECT_EQ(parse_rgb_hex("000000"), (Rgb{0, 0, 0}));
  EXPECT_EQ(parse_rgb_hex("FFFFFF"), (Rgb{255, 255, 255}));
}

TEST(RgbHex, RefusesAnythingElse) {
  for (const char* bad : {"", "#", "12345", "1234567", "GGGGGG", "12 456", "#12345", "##123456", "0x1234", "+12345",
                          "-12345", "12345\xff"})
    EXPECT_FALSE(parse_rgb_hex(bad)) << bad;
  EXPECT_FALSE(
      parse_rgb_hex(std::string_view("12\0"
                                     "456",
                                     6)));  // a NUL is no digit
}

TEST(RgbHex, WritesUpperCaseRrggbbThatReadsBack) {
  EXPECT_EQ(rgb_hex(Rgb{0x1E, 0x50, 0x82}), "1E5082");
  EXPECT_EQ(rgb_hex(Rgb{0, 0, 0}), "000000");
  EXPECT_EQ(rgb_hex(Rgb{0xFF, 0x0A, 0xA0}), "FF0AA0");
  for (int v = 0; v < 256; ++v) {
    const Rgb c{std::uint8_t(v), std::uint8_t(255 - v), std::uint8_t(v * 7)};
    EXPECT_EQ(parse_rgb_hex(rgb_hex(c)), c) << v;
  }
}

TEST(NumberText, IsTheShortestTextThatReadsBack) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(179), "179");
  EXPECT_EQ(number_text(-90), "-90");
  EXPECT_EQ(number_text(1e300), "1e+300");
  EXPECT_EQ(number_text(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(number_text(INFINITY), "inf");
  for (double v : {1.0 / 3, 2.0 / 3, 6371008.8, 5e-324, 1.7976931348623157e308})
    EXPECT_EQ(std::strtod(number_text(v).c_str(), nullptr), v) << number_text(v);
}

TEST(NumberText, FixedTextRoundsToItsDecimals) {
  EXPECT_EQ(fixed_text(2.5, 2), "2.50");
  EXPECT_EQ(fixed_text(0.125, 1), "0.1");  // 0.125 is exact: round half to even
  EXPECT_EQ(fixed_text(-3.14159, 3), "-3.142");
  EXPECT_EQ(fixed_text(7.6, 0), "8");
  EXPECT_EQ(fixed_text(1.7976931348623157e308, 17).size(), 309u + 1 + 17);  // the largest fits
}

TEST(Angles, ConvertWithTheStandardPi) {
  EXPECT_EQ(radians(180), std::numbers::pi);
  EXPECT_EQ(degrees(std::numbers::pi), 180);
  EXPECT_DOUBLE_EQ(radians(90), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(degrees(radians(37.5)), 37.5);
}

TEST(Error, KeepsSubjectAndMessageApart) {
  const Error e("camera.fov_deg", "0 is outside [0.1, 179] degrees");
  EXPECT_EQ(e.subject(), "camera.fov_deg");
  EXPECT_EQ(e.message(), "0 is outside [0.1, 179] degrees");
  EXPECT_STREQ(e.what(), "camera.fov_deg: 0 is outside [0.1, 179] degrees");
  EXPECT_STREQ(Error("", "plain").what(), "plain");
}
