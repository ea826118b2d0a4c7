// Issue 26 over HTTP: a view that shows nothing is still a 200 with its image, and carries a
// `Warning: 199 voxel "..."` header naming why (docs/api.md); a normal view carries none. Real
// server on 127.0.0.1, the generated hills (0..~120 m, slopes under 2.5 m a cell).
#include <gtest/gtest.h>

#include "http_fixture.hpp"

class RenderWarning : public voxel::test::HttpSuite {};

namespace {

// A 48 x 32 view of "hills" at y = 190; `camera` gives x, alt (and alt_ref), heading, pitch.
std::string view(const std::string& camera, const std::string& quality = "fast") {
  return "/v1/render?dataset=hills&y=190&width=48&height=32&quality=" + quality + camera;
}

}  // namespace

TEST_F(RenderWarning, ANormalViewHasNoWarningHeader) {
  auto c = client();
  for (const char* q : {"fast", "balanced", "high", "reference"}) {
    auto res = c.Get(view("&x=150&alt=150&heading=0&pitch=-20", q).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_FALSE(res->has_header("Warning")) << q << ": " << res->get_header_value("Warning");
  }
}

// 5 m under the ground at the camera (agl: above the ground under it), every preset.
TEST_F(RenderWarning, ACameraUnderTheGroundIsA200WithAWarning) {
  auto c = client();
  for (const char* q : {"fast", "balanced", "high", "reference"}) {
    auto res = c.Get(view("&x=150&alt=-5&alt_ref=agl&heading=0&pitch=-20", q).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
    EXPECT_EQ(voxel::test::decode_png_rgb(res->body).width, 48);
    EXPECT_EQ(res->get_header_value_count("Warning"), 1u) << q;
    EXPECT_EQ(res->get_header_value("Warning"), "199 voxel \"camera below the terrain\"") << q;
    // Scripts on other origins may read it.
    EXPECT_NE(res->get_header_value("Access-Control-Expose-Headers").find("Warning"), std::string::npos);
  }
  auto above = c.Get(view("&x=150&alt=5&alt_ref=agl&heading=0&pitch=-20").c_str());
  ASSERT_TRUE(above);
  EXPECT_EQ(above->status, 200);
  EXPECT_FALSE(above->has_header("Warning"));
}

// Looking up at 80 degrees from 500 m over hills of at most 120 m, and facing away from the map
// from outside it: nothing but sky.
TEST_F(RenderWarning, AViewWithNoTerrainIsA200WithAWarning) {
  auto c = client();
  for (const std::string camera : {"&x=150&alt=500&heading=0&pitch=80", "&x=-50&alt=150&heading=270&pitch=-10"}) {
    auto res = c.Get(view(camera).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Warning"), "199 voxel \"no terrain in view\"") << camera;
  }
  // From outside looking at the map (its west wall): terrain, no warning.
  auto wall = c.Get(view("&x=-50&alt=150&heading=90&pitch=-10").c_str());
  ASSERT_TRUE(wall);
  ASSERT_EQ(wall->status, 200) << wall->body;
  EXPECT_FALSE(wall->has_header("Warning")) << wall->get_header_value("Warning");
}
