// The tolerance over HTTP against a real server on 127.0.0.1: every render response says the
// tolerance it worked to (X-Voxel-Tolerance), as docs/api.md states it.
#include <gtest/gtest.h>

#include <string>

#include "http_fixture.hpp"

class ToleranceApi : public voxel::test::HttpSuite {};

namespace {

// A view of "hills" without a quality (hills_query names one).
std::string view(const std::string& extra) {
  return "/v1/render?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&width=96&height=64" + extra;
}

}  // namespace

// A preset sweeps every step of its schedule (it skips none: 0), a given tolerance is echoed in
// the shortest decimal that reads back as it, `reference` is exact; the header is exposed to
// scripts as the viewer reads it.
TEST_F(ToleranceApi, EveryRenderSaysTheToleranceItWorkedTo) {
  auto c = client();
  struct Case {
    std::string query, header;
  };
  const Case cases[] = {{view("&quality=fast"), "0"},
                        {view(""), "0"},
                        {view("&quality=fast&tolerance=2.5"), "2.5"},
                        {view("&quality=high&tolerance=0.125"), "0.125"},
                        {view("&format=depth&tolerance=7"), "7"},
                        {view("&quality=reference&fov=30"), "exact"},
                        {view("&quality=reference&fov=30&tolerance=3"), "exact"}};
  for (const Case& k : cases) {
    auto res = c.Get(k.query.c_str());
    ASSERT_TRUE(res) << k.query;
    ASSERT_EQ(res->status, 200) << k.query << ": " << res->body;
    EXPECT_EQ(res->get_header_value("X-Voxel-Tolerance"), k.header) << k.query;
    EXPECT_NE(res->get_header_value("Access-Control-Expose-Headers").find("X-Voxel-Tolerance"), std::string::npos);
  }
}
