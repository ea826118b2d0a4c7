// GET /v1/render formats (PNG, JPEG, WebP by format= or Accept), the timing headers, the lanes
// (a fast view is not queued behind a reference one) and cancellation (deadline, client gone),
// against a real server on 127.0.0.1.
#include <gtest/gtest.h>

#include <future>
#include <map>

#include "http_fixture.hpp"
#include "metrics_probe.hpp"
#include "voxel/codec/codec.hpp"

using voxel::test::hills_query;
using voxel::test::metric;
using voxel::test::wait_until;

namespace {

voxel::Image decode(const std::string& body, const std::string& type) {
  auto* p = reinterpret_cast<const std::uint8_t*>(body.data());
  if (type == "image/jpeg") return voxel::codec::decode_jpeg(p, body.size());
  if (type == "image/webp") return voxel::codec::decode_webp(p, body.size());
  return voxel::test::decode_png_rgb(body);
}

}  // namespace

class RenderFormats : public voxel::test::HttpSuite {};

// PNG is exact (it decodes to the pixels the JPEG and WebP were made from); the lossy ones at their
// default quality 85 on this one 96 x 64 view (hills_query), where edges are a large share of the
// pixels. Measured (build/tests/server/test_server --gtest_filter='RenderFormats.EachFormat*',
// the printed lines): JPEG 30.2 dB, WebP 31.3 dB. Each bound sits 1 dB under its measured figure,
// so a coarser quantiser, a dropped chroma plane or a wrong colour conversion fails (an earlier
// 28 dB bound for both let JPEG lose 2.2 dB and WebP 3.3 dB unseen).
const std::map<std::string, double> kMinPsnrDb = {{"jpeg", 29.2}, {"webp", 30.3}};

TEST_F(RenderFormats, EachFormatDecodesBackToTheRenderedPixels) {
  auto c = client();
  auto png = c.Get(hills_query("&format=png").c_str());
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200) << png->body;
  voxel::Image truth = decode(png->body, "image/png");
  std::set<std::string> etags{png->get_header_value("ETag")};
  for (std::string f : {"jpeg", "webp"}) {
    auto res = c.Get(hills_query("&format=" + f).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "image/" + f);
    voxel::Image img = decode(res->body, "image/" + f);
    ASSERT_EQ(img.width, truth.width);
    double db = voxel::codec::psnr(truth, img);
    std::printf("%s PSNR %.2f dB, %zu bytes (PNG %zu)\n", f.c_str(), db, res->body.size(), png->body.size());
    EXPECT_GE(db, kMinPsnrDb.at(f)) << f;
    EXPECT_TRUE(etags.insert(res->get_header_value("ETag")).second) << "ETag must differ per format: " << f;
    // A different image quality is a different image, so a different ETag too.
    auto q = c.Get(hills_query("&format=" + f + "&jpeg_quality=40").c_str());
    ASSERT_TRUE(q);
    ASSERT_EQ(q->status, 200) << q->body;
    EXPECT_TRUE(etags.insert(q->get_header_value("ETag")).second) << f << " jpeg_quality=40";
    EXPECT_LT(q->body.size(), res->body.size()) << f;
  }
}

TEST_F(RenderFormats, AcceptPicksTheFormatWhenFormatIsAbsent) {
  auto c = client();
  auto webp = c.Get(hills_query().c_str(), {{"Accept", "image/webp,image/*;q=0.8"}});
  auto jpeg = c.Get(hills_query().c_str(), {{"Accept", "image/jpeg"}});
  auto any = c.Get(hills_query().c_str(), {{"Accept", "*/*"}});
  auto forced = c.Get(hills_query("&format=png").c_str(), {{"Accept", "image/webp"}});
  ASSERT_TRUE(webp && jpeg && any && forced);
  EXPECT_EQ(webp->get_header_value("Content-Type"), "image/webp");
  EXPECT_EQ(jpeg->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_EQ(any->get_header_value("Content-Type"), "image/png");  // the configured default
  EXPECT_EQ(forced->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(webp->get_header_value("Vary"), "Accept");
  EXPECT_NE(webp->get_header_value("ETag"), jpeg->get_header_value("ETag"));
}

TEST_F(RenderFormats, BadFormatOrQualityNamesTheParameter) {
  auto c = client();
  voxel::test::expect_json_error(c.Get(hills_query("&format=gif").c_str()), 400, "format", "gif");
  voxel::test::expect_json_error(c.Get(hills_query("&format=jpeg&jpeg_quality=0").c_str()), 400, "jpeg_quality", "q0");
  voxel::test::expect_json_error(c.Get(hills_query("&format=jpeg&jpeg_quality=101").c_str()), 400, "jpeg_quality",
                                 "q101");
  voxel::test::expect_json_error(c.Get(hills_query("&format=jpeg&jpeg_quality=85.5").c_str()), 400, "jpeg_quality",
                                 "not whole");
  // `quality` is only the preset (issue 29): a number there names jpeg_quality in the message.
  auto number = c.Get("/v1/render?dataset=hills&x=150&y=190&alt=150&format=jpeg&quality=85");
  voxel::test::expect_json_error(number, 400, "quality", "a number as quality");
  ASSERT_TRUE(number);
  EXPECT_NE(number->body.find("jpeg_quality"), std::string::npos) << number->body;
  voxel::test::expect_json_error(c.Get(hills_query("&quality=high").c_str()), 400, "quality", "two presets");
}

TEST_F(RenderFormats, TimingHeadersSplitQueueRenderAndEncode) {
  auto c = client();
  auto res = c.Get(hills_query("&format=jpeg&fov=71").c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  for (const char* h : {"X-Voxel-Render-Ms", "X-Voxel-Queue-Ms", "X-Voxel-Encode-Ms"}) {
    ASSERT_TRUE(res->has_header(h)) << h;
    double v = std::stod(res->get_header_value(h));
    EXPECT_GE(v, 0) << h;
    EXPECT_LT(v, 5000) << h;
  }
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_GE(metric(m->body, "voxel_render_queue_seconds_count"), 1);
  EXPECT_GE(metric(m->body, "voxel_encode_duration_seconds_count"), 1);
}

namespace {

// A server whose heavy lane holds one render at a time on one thread.
voxel::ServerConfig lanes_config(const std::string& datasets, int heavy_deadline_ms) {
  auto config = voxel::test::test_config(datasets);
  config.limits.max_concurrent_renders = 4;
  config.lanes.heavy.max_cost = 1;
  config.lanes.heavy.max_queued = 0;
  config.lanes.heavy.render_threads = 1;
  config.lanes.heavy.deadline_ms = heavy_deadline_ms;
  return config;
}

const std::string kSlow =
    "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=640&height=480&quality=reference";

}  // namespace

// Each test below waits on what happened (a gauge, a counter, a reply) with one generous overall
// timeout (voxel::test::kEventTimeout), never on a sub-second wall-clock limit.

// A fast view goes through its own lane: it is answered while the reference render it arrived
// behind is still running (a fast view queued behind it would be answered after it).
TEST(Lanes, AFastViewIsNotQueuedBehindAReferenceOne) {
  voxel::test::TempDir dir;
  voxel::test::LiveServer server(lanes_config(voxel::test::write_hills_datasets(dir), 600000));
  auto slow_client = server.client();
  slow_client.set_read_timeout(voxel::test::kEventTimeout);
  auto slow = std::async(std::launch::async, [&] {
    auto r = slow_client.Get(kSlow.c_str());
    return r ? r->status : -1;
  });
  auto in_flight = [&] { return voxel::test::server_metric(server, "voxel_renders_in_flight") >= 1; };
  ASSERT_TRUE(wait_until(in_flight));
  // A second heavy request finds the heavy lane full (no queue): 503 at once.
  auto refused = server.client().Get((kSlow + "&fov=70").c_str());
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 503);
  EXPECT_EQ(refused->get_header_value("Retry-After"), "1");
  // A fast one goes through its own lane while the reference render still runs.
  auto fast = server.client().Get(hills_query("&fov=65").c_str());
  ASSERT_TRUE(fast);
  EXPECT_EQ(fast->status, 200);
  EXPECT_EQ(slow.wait_for(std::chrono::seconds(0)), std::future_status::timeout)
      << "the reference render was answered before the fast view";
  EXPECT_TRUE(in_flight()) << "the reference render should still be running";
  // End the reference render (client gone) instead of waiting for it.
  slow_client.stop();
  EXPECT_EQ(slow.get(), -1);
  EXPECT_TRUE(wait_until([&] { return voxel::test::server_metric(server, "voxel_renders_in_flight") == 0; }));
}

// The renderer raises the deadline only between sample columns, so a 504 with the deadline counter
// at 1 means the render was stopped part-way; a renderer that ignored the deadline would answer 200.
TEST(Cancellation, APassedDeadlineStopsTheRenderWith504AndRetryAfter) {
  voxel::test::TempDir dir;
  voxel::test::LiveServer server(lanes_config(voxel::test::write_hills_datasets(dir), 100));
  auto c = server.client();
  c.set_read_timeout(voxel::test::kEventTimeout);
  auto res = c.Get(kSlow.c_str());
  voxel::test::expect_json_error(res, 504, "", "deadline");
  EXPECT_EQ(res->get_header_value("Retry-After"), "1");
  auto m = server.client().Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "voxel_renders_cancelled_total{reason=\"deadline\"}"), 1) << m->body;
  EXPECT_EQ(metric(m->body, "voxel_renders_in_flight"), 0);
  EXPECT_EQ(metric(m->body, "voxel_render_duration_seconds_count"), 0) << "no render may have finished";
}

TEST(Cancellation, AClientThatGoesAwayStopsItsRender) {
  voxel::test::TempDir dir;
  voxel::test::LiveServer server(lanes_config(voxel::test::write_hills_datasets(dir), 600000));
  {
    auto c = server.client();
    c.set_read_timeout(voxel::test::kEventTimeout);
    auto r = std::async(std::launch::async, [&] { return bool(c.Get(kSlow.c_str())); });
    ASSERT_TRUE(wait_until([&] { return voxel::test::server_metric(server, "voxel_renders_in_flight") == 1; }));
    c.stop();  // closes the connection while the render runs
    EXPECT_FALSE(r.get());
  }
  // The render stops (counted as client_gone) rather than running on to a reply nobody reads.
  auto cancelled = [&] {
    auto m = server.client().Get("/metrics");
    return m && metric(m->body, "voxel_renders_cancelled_total{reason=\"client_gone\"}") == 1 &&
           metric(m->body, "voxel_renders_in_flight") == 0;
  };
  EXPECT_TRUE(wait_until(cancelled));
  EXPECT_EQ(voxel::test::server_metric(server, "voxel_render_duration_seconds_count"), 0)
      << "the render ran to its end";
  // The heavy lane is free again.
  auto again = server.client().Get(
      "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=32&height=24&quality=reference");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
}
