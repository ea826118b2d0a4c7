// Range on renders (issue 31, item 3): at most a few ascending, non-overlapping ranges are
// honoured; anything else (thousands of "0-", overlaps, several Range lines) is served as the
// whole body once. Fails on the server that built a multipart body of every range asked for
// (2000 ranges of a 632 KB render: 1.26 GB).
#include <gtest/gtest.h>

#include "http_fixture.hpp"

namespace {

using namespace std::chrono_literals;

class Range : public voxel::test::HttpSuite {
 protected:
  // The render of hills_query() with `range` as its Range header.
  static httplib::Result get_with_range(const std::string& range) {
    auto c = client();
    c.set_read_timeout(30s);
    return c.Get(voxel::test::hills_query().c_str(), {{"Range", range}});
  }
  static std::string whole() {
    auto c = client();
    auto res = c.Get(voxel::test::hills_query().c_str());
    return res && res->status == 200 ? res->body : "";
  }
};

TEST_F(Range, AFloodOfRangesIsServedAsTheWholeBodyOnce) {
  const std::string body = whole();
  ASSERT_FALSE(body.empty());
  std::string flood = "bytes=0-";
  for (int i = 1; i < 2000; ++i) flood += ",0-";
  auto res = get_with_range(flood);
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->body.size(), body.size()) << "a multipart body of the ranges was built";
  EXPECT_EQ(res->body, body);
}

TEST_F(Range, OverlappingOrTooManyRangesGetTheWholeBody) {
  const std::string body = whole();
  ASSERT_FALSE(body.empty());
  for (const std::string range : {"bytes=0-99,50-149", "bytes=100-199,0-49", "bytes=0-9,20-29,40-49,60-69,80-89",
                                  "bytes=-10,0-5", "bytes=0-,10-20", "bytes=5-1", "items=0-10"}) {
    auto res = get_with_range(range);
    ASSERT_TRUE(res) << range;
    EXPECT_EQ(res->status, 200) << range;
    EXPECT_EQ(res->body, body) << range;
  }
}

TEST_F(Range, AFewAscendingRangesAreHonoured) {
  const std::string body = whole();
  ASSERT_GT(body.size(), 200u);
  auto one = get_with_range("bytes=10-19");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->status, 206);
  EXPECT_EQ(one->body, body.substr(10, 10));
  auto suffix = get_with_range("bytes=-16");
  ASSERT_TRUE(suffix);
  EXPECT_EQ(suffix->status, 206);
  EXPECT_EQ(suffix->body, body.substr(body.size() - 16));
  auto two = get_with_range("bytes=0-9, 100-109");
  ASSERT_TRUE(two);
  EXPECT_EQ(two->status, 206);
  EXPECT_NE(two->get_header_value("Content-Type").find("multipart/byteranges"), std::string::npos);
  EXPECT_NE(two->body.find(body.substr(100, 10)), std::string::npos);
  EXPECT_LT(two->body.size(), 1000u);
}

TEST_F(Range, SeveralRangeHeaderLinesGetTheWholeBody) {
  const std::string body = whole();
  ASSERT_FALSE(body.empty());
  auto c = client();
  auto res = c.Get(voxel::test::hills_query().c_str(), {{"Range", "bytes=0-9"}, {"Range", "bytes=20-29"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->body, body);
}

}  // namespace
