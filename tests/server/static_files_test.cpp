// The static responses (issue 29, the first frame): the viewer page carries what it needs before
// its first frame (the server's limits and formats), and every static file has a strong ETag that
// a reload revalidates to a bodiless 304.
#include <gtest/gtest.h>

#include <string>

#include "http_fixture.hpp"

using voxel::test::parse_json;

class StaticFiles : public voxel::test::HttpSuite {};

namespace {

// The JSON the server wrote between /*NAME*/ and /*end*/ in the viewer page.
nlohmann::json marked_value(const std::string& page, const std::string& name) {
  const std::string begin = "/*" + name + "*/";
  const std::size_t a = page.find(begin), b = a == std::string::npos ? a : page.find("/*end*/", a);
  if (b == std::string::npos) return nullptr;
  return nlohmann::json::parse(page.substr(a + begin.size(), b - a - begin.size()), nullptr, false);
}

}  // namespace

TEST_F(StaticFiles, ViewerPageCarriesTheServersLimitsAndFormats) {
  auto c = client();
  auto res = c.Get("/");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  const auto limits = marked_value(res->body, "server-limits");
  ASSERT_TRUE(limits.is_object()) << "no /*server-limits*/ in the page";
  // test_config's limits (2000 x 2000 sides, 1e6 pixels), not the page's fallback for file://.
  EXPECT_EQ(limits["width"], 2000);
  EXPECT_EQ(limits["height"], 2000);
  EXPECT_EQ(limits["pixels"], 1000000);
  // The same image formats as the API document's enum for GET /v1/render, without depth.
  auto doc = parse_json(c.Get("/v1/openapi.json")->body);
  std::set<std::string> documented, written;
  for (const auto& p : doc["paths"]["/v1/render"]["get"]["parameters"])
    if (p["name"] == "format")
      for (const auto& f : p["schema"]["enum"])
        if (f != "depth") documented.insert(f.get<std::string>());
  for (const auto& f : limits["formats"]) written.insert(f.get<std::string>());
  EXPECT_EQ(written, documented);
}

TEST_F(StaticFiles, EveryStaticFileRevalidatesWithItsETag) {
  auto c = client();
  for (const char* path : {"/", "/docs", "/docs/redoc.standalone.js", "/web/maplibre-gl.js", "/web/maplibre-gl.css"}) {
    auto first = c.Get(path);
    ASSERT_TRUE(first) << path;
    ASSERT_EQ(first->status, 200) << path;
    const std::string etag = first->get_header_value("ETag");
    EXPECT_EQ(etag.size(), 34u) << path << ": " << etag;  // a strong tag: 32 hex digits in quotes
    EXPECT_FALSE(first->get_header_value("Cache-Control").empty()) << path;
    auto again = c.Get(path, {{"If-None-Match", etag}});
    ASSERT_TRUE(again) << path;
    EXPECT_EQ(again->status, 304) << path;
    EXPECT_TRUE(again->body.empty()) << path;
    EXPECT_EQ(again->get_header_value("ETag"), etag) << path;
    auto other = c.Get(path, {{"If-None-Match", "\"0123\""}});
    ASSERT_TRUE(other) << path;
    EXPECT_EQ(other->status, 200) << path;
    EXPECT_EQ(other->body, first->body) << path;
  }
  // The pages are revalidated on every load (a new server version is seen at once).
  EXPECT_EQ(c.Get("/")->get_header_value("Cache-Control"), "no-cache");
  // Different files, different tags.
  EXPECT_NE(c.Get("/")->get_header_value("ETag"), c.Get("/docs")->get_header_value("ETag"));
}

TEST_F(StaticFiles, GzipIsSentWhenTakenAndBrotliNever) {
  auto c = client();
  c.set_decompress(false);
  for (const char* path : {"/", "/docs", "/web/maplibre-gl.js", "/web/maplibre-gl.css"}) {
    auto plain = c.Get(path);
    // What Chromium sends: gzip, never httplib's per-response brotli at quality 11.
    auto gz = c.Get(path, {{"Accept-Encoding", "gzip, deflate, br, zstd"}});
    ASSERT_TRUE(plain && gz) << path;
    ASSERT_EQ(gz->status, 200) << path;
    EXPECT_EQ(plain->get_header_value("Content-Encoding"), "") << path;
    EXPECT_EQ(gz->get_header_value("Content-Encoding"), "gzip") << path;
    EXPECT_EQ(gz->get_header_value("Vary"), "Accept-Encoding") << path;
    // Half the size or less but for /docs, whose few hundred bytes deflate less.
    EXPECT_LT(gz->body.size() * (plain->body.size() > 4096 ? 2 : 1), plain->body.size())
        << path << ": " << gz->body.size() << " of " << plain->body.size();
    // Another representation, another strong tag; each revalidates to 304.
    const std::string tag = gz->get_header_value("ETag");
    EXPECT_NE(tag, plain->get_header_value("ETag")) << path;
    auto again = c.Get(path, {{"Accept-Encoding", "gzip"}, {"If-None-Match", tag}});
    ASSERT_TRUE(again) << path;
    EXPECT_EQ(again->status, 304) << path;
    // A client that takes only br (or refuses gzip) gets the bytes as they are.
    for (const char* only : {"br", "gzip;q=0, br"}) {
      auto br = c.Get(path, {{"Accept-Encoding", only}});
      ASSERT_TRUE(br) << path;
      EXPECT_EQ(br->get_header_value("Content-Encoding"), "") << path << " " << only;
      EXPECT_EQ(br->body, plain->body) << path << " " << only;
    }
  }
  // The gzip'd bytes inflate to the page (httplib's client inflates them).
  auto inflating = client();
  auto page = inflating.Get("/", {{"Accept-Encoding", "gzip"}});
  ASSERT_TRUE(page);
  EXPECT_EQ(page->body, c.Get("/")->body);
}
