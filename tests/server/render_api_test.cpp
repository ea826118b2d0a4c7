// GET /v1/render against a real server on 127.0.0.1: images, depth, ETags, and every bad input.
#include <gtest/gtest.h>

#include "http_fixture.hpp"

using voxel::test::expect_json_error;
using voxel::test::hills_query;

class RenderApi : public voxel::test::HttpSuite {};

TEST_F(RenderApi, ReturnsPngOfTheRequestedSizeWithCacheHeaders) {
  auto c = client();
  auto res = c.Get(hills_query().c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(res->get_header_value("Cache-Control"), "public, max-age=3600");
  EXPECT_EQ(res->get_header_value("X-Voxel-Instance"), "test");
  EXPECT_EQ(res->get_header_value("Access-Control-Allow-Origin"), "*");
  EXPECT_NE(res->get_header_value("Access-Control-Expose-Headers").find("X-Voxel-Camera"), std::string::npos);
  std::string etag = res->get_header_value("ETag");
  EXPECT_EQ(etag.size(), 34u) << etag;
  EXPECT_EQ(etag.front(), '"');
  auto image = voxel::test::decode_png_rgb(res->body);
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 64);
  // Looking down at the hills: the bottom row is terrain, not the sky of the top row.
  EXPECT_NE(image.at(48, 63), image.at(48, 0));
}

TEST_F(RenderApi, EtagIsStrongStableAndNamesTheRequest) {
  auto c = client();
  auto a = c.Get(hills_query().c_str());
  // Same request, parameters reordered and numbers spelled differently: same tag.
  auto b =
      c.Get("/v1/render?quality=fast&height=64&width=96&pitch=-20.0&heading=0&alt=1.5e2&y=190&x=150.000&dataset=hills");
  auto other = c.Get(hills_query("&fov=60").c_str());
  ASSERT_TRUE(a && b && other);
  ASSERT_EQ(b->status, 200) << b->body;
  EXPECT_EQ(a->get_header_value("ETag"), b->get_header_value("ETag"));
  EXPECT_EQ(a->body, b->body);
  EXPECT_NE(a->get_header_value("ETag"), other->get_header_value("ETag"));
  std::string etag = a->get_header_value("ETag");
  for (const std::string& header : {etag, "W/" + etag, "\"x\", " + etag, std::string("*")}) {
    auto r = c.Get(hills_query().c_str(), {{"If-None-Match", header}});
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 304) << header;
    EXPECT_TRUE(r->body.empty());
    EXPECT_EQ(r->get_header_value("ETag"), etag);
  }
  auto miss = c.Get(hills_query().c_str(), {{"If-None-Match", "\"0123\""}});
  ASSERT_TRUE(miss);
  EXPECT_EQ(miss->status, 200);
}

TEST_F(RenderApi, DepthIsSixteenBitWithSkyAt65535) {
  auto c = client();
  // Pitched up at the horizon: the top rows are sky, the bottom rows are terrain.
  auto res =
      c.Get("/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=10&width=64&height=48&format=depth&distance=400");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  auto depth = voxel::test::decode_png_grey(res->body);
  EXPECT_EQ(depth.bits, 16);
  EXPECT_EQ(depth.width, 64);
  EXPECT_EQ(depth.at(32, 0), 65535);
  EXPECT_LT(depth.at(32, 47), 65535);
  EXPECT_GT(depth.at(32, 47), 0);
  double scale = std::stod(res->get_header_value("X-Voxel-Depth-Scale"));
  EXPECT_NEAR(scale, 400.0 / 65534, 1e-12);
  auto png = c.Get("/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=10&width=64&height=48&distance=400");
  ASSERT_TRUE(png);
  EXPECT_NE(png->get_header_value("ETag"), res->get_header_value("ETag"));
}

struct BadQuery {
  std::string query;
  int status;
  std::string param;
};

TEST_F(RenderApi, EveryBadParameterIsNamed) {
  const std::string base = "/v1/render?dataset=hills";
  const std::string pos = "&x=150&y=190&alt=150";
  const std::vector<BadQuery> cases = {
      {"/v1/render?x=1&y=1&alt=1", 400, "dataset"},
      {base + "&y=190&alt=150", 400, "x"},
      {base + "&x=150&alt=150", 400, "y"},
      // no alt: the suggested camera's (issue 29); alt_ref=agl still needs one
      {base + "&x=150&y=190&alt_ref=agl", 400, "alt_ref"},
      {base + pos + "&x=3", 400, "x"},
      {base + pos + "&dataset=hills", 400, "dataset"},
      {base + "&x=abc&y=190&alt=150", 400, "x"},
      {base + "&x=&y=190&alt=150", 400, "x"},
      {base + "&x=nan&y=190&alt=150", 400, "x"},
      {base + "&x=inf&y=190&alt=150", 400, "x"},
      {base + "&x=-infinity&y=190&alt=150", 400, "x"},
      {base + "&x=1e999&y=190&alt=150", 400, "x"},
      {base + "&x=12px&y=190&alt=150", 400, "x"},
      {base + "&x=1e300&y=190&alt=150", 400, "x"},
      {base + "&x=150&y=190&alt=1e12", 400, "alt"},
      {base + pos + "&pitch=90", 400, "pitch"},
      {base + pos + "&pitch=-90", 400, "pitch"},
      {base + pos + "&fov=0", 400, "fov"},
      {base + pos + "&fov=180", 400, "fov"},
      {base + pos + "&heading=NaN", 400, "heading"},
      {base + pos + "&width=0", 400, "width"},
      {base + pos + "&width=-5", 400, "width"},
      {base + pos + "&width=1.5", 400, "width"},
      {base + pos + "&width=99999999999999999999", 400, "width"},
      {base + pos + "&height=tall", 400, "height"},
      {base + pos + "&distance=0", 400, "distance"},
      {base + pos + "&distance=-3", 400, "distance"},
      {base + pos + "&quality=ultra", 400, "quality"},
      {base + pos + "&sky=GGGGGG", 400, "sky"},
      {base + pos + "&sky=12345", 400, "sky"},
      {base + pos + "&fog=0", 400, "fog"},
      {base + pos + "&format=gif", 400, "format"},
      {base + pos + "&alt_ref=sea", 400, "alt_ref"},
      {base + pos + "&zoom=2", 400, "zoom"},
      {base + pos + "&lat=10&lon=10", 400, "lat"},
      {base + "&lat=10&lon=10&alt=100", 400, "lat"},  // hills has no georeference
      {base + "&lat=91&lon=10&alt=100", 400, "lat"},
      {base + "&lat=45&lon=181&alt=100", 400, "lon"},
      {base + "&lat=45&alt=100", 400, "lon"},
      {base + "&x=-1000&y=190&alt=10&alt_ref=agl", 400, "x"},  // no ground outside the map
      {"/v1/render?dataset=nope" + pos, 404, "dataset"},
      {"/v1/render?dataset=..%2F..%2Fetc" + pos, 400, "dataset"},
      {"/v1/render?dataset=.." + pos, 400, "dataset"},
      {"/v1/render?dataset=a%2Fb" + pos, 400, "dataset"},
      {"/v1/render?dataset=%2Fetc" + pos, 400, "dataset"},
      {"/v1/render?dataset=" + pos, 400, "dataset"},
  };
  auto c = client();
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.query);
    expect_json_error(c.Get(bad.query.c_str()), bad.status, bad.param, bad.query);
  }
}

TEST_F(RenderApi, RequestsOverALimitSayWhichLimit) {
  auto c = client();
  const std::string pos = "/v1/render?dataset=hills&x=150&y=190&alt=150";
  struct Case {
    std::string extra, param, limit;
  };
  // test_config: max_width = max_height = 2000, max_pixels = 1e6, max_distance = 5000.
  for (const Case& k :
       {Case{"&width=2001", "width", "max_width"}, Case{"&height=100000", "height", "max_height"},
        Case{"&width=1500&height=1000", "width", "max_pixels"}, Case{"&distance=5000.5", "distance", "max_distance"},
        Case{"&distance=1e308", "distance", "max_distance"}}) {
    auto res = c.Get((pos + k.extra).c_str());
    expect_json_error(res, 413, k.param, k.extra);
    ASSERT_TRUE(res);
    EXPECT_NE(res->body.find(k.limit), std::string::npos) << res->body;
  }
}

TEST_F(RenderApi, AglAltitudeIsAboveTheGround) {
  auto c = client();
  auto msl = c.Get("/v1/render?dataset=hills&x=150&y=100&alt=150&width=32&height=24");
  auto agl = c.Get("/v1/render?dataset=hills&x=150&y=100&alt=20&alt_ref=agl&width=32&height=24");
  ASSERT_TRUE(msl && agl);
  ASSERT_EQ(agl->status, 200) << agl->body;
  auto cam_msl = voxel::test::parse_json(msl->get_header_value("X-Voxel-Camera"));
  auto cam_agl = voxel::test::parse_json(agl->get_header_value("X-Voxel-Camera"));
  EXPECT_DOUBLE_EQ(cam_msl["z"].get<double>(), 150.0);  // cell_size_m = 1
  // The generated hills at (150, 100) are between 0 and 120 m: the camera is 20 m above them.
  double z = cam_agl["z"].get<double>();
  EXPECT_GT(z, 20.0);
  EXPECT_LT(z, 140.0);
}
