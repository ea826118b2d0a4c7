// Numeric extremes at the edges of every domain: refused with the parameter named, never wrapped,
// never a crash or an allocation the limits did not allow.
#include <gtest/gtest.h>

#include "http_fixture.hpp"
#include "voxel/core/error.hpp"

using voxel::test::expect_json_error;

namespace {

std::string config_error_subject(const nlohmann::json& j) {
  try {
    voxel::config_from_json(j, "test.json");
  } catch (const voxel::Error& e) {
    return e.subject();
  }
  return "";
}

}  // namespace

TEST(ConfigExtremes, HugeAndNegativeNumbersAreRefusedNotWrapped) {
  EXPECT_EQ(config_error_subject({{"port", 1e300}}), "port");
  EXPECT_EQ(config_error_subject({{"port", -1}}), "port");
  EXPECT_EQ(config_error_subject({{"tile_cache_mb", -1}}), "tile_cache_mb");
  EXPECT_EQ(config_error_subject({{"threads", 4294967297.0}}), "threads");
  EXPECT_EQ(config_error_subject({{"limits", {{"max_pixels", 9.3e18}}}}), "limits.max_pixels");
  EXPECT_EQ(config_error_subject({{"limits", {{"max_distance", 1e308}}}}), "limits.max_distance");
  EXPECT_EQ(config_error_subject({{"limits", {{"max_distance", -0.0}}}}), "limits.max_distance");
  EXPECT_EQ(config_error_subject({{"limits", {{"max_width", 65536}}}}), "");
  EXPECT_EQ(config_error_subject({{"limits", {{"max_width", 65537}}}}), "limits.max_width");
}

class RenderExtremes : public voxel::test::HttpSuite {};

TEST_F(RenderExtremes, EdgesOfEachDomain) {
  auto c = client();
  const std::string base = "/v1/render?dataset=hills";
  struct Case {
    std::string extra;
    int status;
    std::string param;
  };
  const std::vector<Case> cases = {
      {"&x=1099511627776&y=0&alt=100", 200, ""},  // 2^40 cells: far off the map, all sky
      {"&x=-1099511627776&y=0&alt=100", 200, ""},
      {"&x=1099511627777&y=0&alt=100", 400, "x"},
      {"&x=150&y=1e-320&alt=100", 200, ""},  // subnormal
      {"&x=150&y=100&alt=10000000", 200, ""},
      {"&x=150&y=100&alt=10000001", 400, "alt"},
      {"&x=150&y=100&alt=-1000000", 200, ""},
      {"&x=150&y=100&alt=100&heading=1000000", 200, ""},
      {"&x=150&y=100&alt=100&heading=-1000000.5", 400, "heading"},
      {"&x=150&y=100&alt=100&pitch=89.999999", 200, ""},
      {"&x=150&y=100&alt=100&pitch=-89.999999", 200, ""},
      {"&x=150&y=100&alt=100&fov=1e-9", 400, "fov"},  // below the stated minimum 0.1
      {"&x=150&y=100&alt=100&fov=1e-320", 400, "fov"},
      {"&x=150&y=100&alt=100&fov=0.1", 200, ""},
      {"&x=150&y=100&alt=100&fov=179", 200, ""},
      {"&x=150&y=100&alt=100&fov=179.999999", 400, "fov"},  // above the stated maximum 179
      {"&x=150&y=100&alt=100&distance=1e-300", 200, ""},
      {"&x=150&y=100&alt=100&distance=5000", 200, ""},
      {"&x=150&y=100&alt=100&fog=1e-300", 200, ""},
      {"&x=150&y=100&alt=100&fog=1e308", 200, ""},
      {"&x=150&y=100&alt=100&width=2147483648", 413, "width"},
      {"&x=150&y=100&alt=100&width=9223372036854775807", 413, "width"},
      {"&x=150&y=100&alt=100&width=9223372036854775808", 400, "width"},
      {"&x=150&y=100&alt=100&height=-9223372036854775808", 400, "height"},
      {"&x=1.7976931348623157e308&y=0&alt=100", 400, "x"},
      {"&x=150&y=100&alt=100&pitch=-0", 200, ""},
      {"&x=+150&y=100&alt=100", 200, ""},
      {"&x=0x10&y=100&alt=100", 400, "x"},
      {"&x=1%2C5&y=100&alt=100", 400, "x"},  // "1,5": no locale decimals
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.extra);
    std::string query = base + k.extra;
    if (k.extra.find("width=") == std::string::npos) query += "&width=16";
    if (k.extra.find("height=") == std::string::npos) query += "&height=12";
    auto r = c.Get(query.c_str());
    ASSERT_TRUE(r);
    if (k.status == 200) {
      EXPECT_EQ(r->status, 200) << r->body;
      EXPECT_EQ(voxel::test::decode_png_rgb(r->body).width, 16);
    } else {
      expect_json_error(r, k.status, k.param, k.extra);
    }
  }
}
