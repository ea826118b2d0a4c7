// GET /v1/render formats (PNG, JPEG, WebP by format= or Accept), the timing headers, the lanes
// (a fast view is not queued behind a reference one) and cancellation (deadline, client gone),
// against a real server on 127.0.0.1.
#include <gtest/gtest.h>

#include <future>
#include <map>
#include <regex>

#include "http_fixture.hpp"
#include "voxel/codec/codec.hpp"

using voxel::test::hills_query;

namespace {

voxel::Image decode(const std::string& body, const std::string& type) {
  auto* p = reinterpret_cast<const std::uint8_t*>(body.data());
  if (type == "image/jpeg") return voxel::codec::decode_jpeg(p, body.size());
  if (type == "image/webp") return voxel::codec::decode_webp(p, body.size());
  return voxel::test::decode_png_rgb(body);
}

double metric(const std::string& text, const std::string& series) {
  std::smatch m;
  std::regex re("\n" + std::regex_replace(series, std::regex(R"([{}"\\])"), R"(\$&)") + " ([0-9.e+-]+)");
  return std::regex_search(text, m, re) ? std::stod(m[1]) : -1;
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
    auto q = c.Get(hills_query("&format=" + f + "&quality=40").c_str());
    ASSERT_TRUE(q);
    ASSERT_EQ(q->status, 200) << q->body;
    EXPECT_TRUE(etags.insert(q->get_header_value("ETag")).second) << f << " quality=40";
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
  voxel::test::expect_json_error(c.Get(hills_query("&format=jpeg&quality=0").c_str()), 400, "quality", "q0");
  voxel::test::expect_json_error(c.Get(hills_query("&format=jpeg&quality=101").c_str()), 400, "quality", "q101");
  voxel::test::expect_json_error(c.Get(hills_query("&quality=50&quality=60").c_str()), 400, "quality", "two");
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

bool wait_until(const std::function<bool()>& ok, std::chrono::milliseconds timeout) {
  auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return ok();
}

}  // namespace

TEST(Lanes, AFastViewIsNotQueuedBehindAReferenceOne) {
  voxel::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  voxel::test::write_generated_dataset(dir / "datasets/hills");
  voxel::test::LiveServer server(lanes_config(dir / "datasets", 60000));
  // The slow client gives up after 1.5 s, which also cancels the render (client gone).
  auto slow = std::async(std::launch::async, [&] {
    auto c = server.client();
    c.set_read_timeout(1, 500000);
    auto r = c.Get(kSlow.c_str());
    return r ? r->status : -1;
  });
  auto in_flight = [&] {
    auto m = server.client().Get("/metrics");
    return m && metric(m->body, "voxel_renders_in_flight") >= 1;
  };
  ASSERT_TRUE(wait_until(in_flight, std::chrono::seconds(5)));
  // A second heavy request finds the heavy lane full (no queue): 503 at once.
  auto refused = server.client().Get((kSlow + "&fov=70").c_str());
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 503);
  EXPECT_EQ(refused->get_header_value("Retry-After"), "1");
  // A fast one goes through its own lane while the reference render still runs.
  auto t0 = std::chrono::steady_clock::now();
  auto fast = server.client().Get(hills_query("&fov=65").c_str());
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(fast);
  EXPECT_EQ(fast->status, 200);
  EXPECT_LT(std::stod(fast->get_header_value("X-Voxel-Queue-Ms")), 50.0);
  EXPECT_TRUE(in_flight()) << "the reference render should still be running";
  EXPECT_LT(ms, 1000.0);
  // The reference render either finished or its client gave up at 1.5 s, depending on the
  // machine's speed: this test is about the lanes (cancellation has its own test below).
  const int slow_status = slow.get();
  EXPECT_TRUE(slow_status == -1 || slow_status == 200) << slow_status;
}

TEST(Cancellation, APassedDeadlineStopsTheRenderWith504AndRetryAfter) {
  voxel::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  voxel::test::write_generated_dataset(dir / "datasets/hills");
  voxel::test::LiveServer server(lanes_config(dir / "datasets", 100));
  auto t0 = std::chrono::steady_clock::now();
  auto res = server.client().Get(kSlow.c_str());
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  voxel::test::expect_json_error(res, 504, "", "deadline");
  EXPECT_EQ(res->get_header_value("Retry-After"), "1");
  EXPECT_LT(ms, 600.0) << "the render must stop soon after its 100 ms deadline";
  auto m = server.client().Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(metric(m->body, "voxel_renders_cancelled_total{reason=\"deadline\"}"), 1) << m->body;
  EXPECT_EQ(metric(m->body, "voxel_renders_in_flight"), 0);
}

TEST(Cancellation, AClientThatGoesAwayStopsItsRender) {
  voxel::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  voxel::test::write_generated_dataset(dir / "datasets/hills");
  voxel::test::LiveServer server(lanes_config(dir / "datasets", 60000));
  {
    auto c = server.client();
    c.set_read_timeout(0, 200000);  // gives up after 0.2 s and closes the connection
    auto r = c.Get(kSlow.c_str());
    EXPECT_FALSE(r);
  }
  auto t0 = std::chrono::steady_clock::now();
  auto cancelled = [&] {
    auto m = server.client().Get("/metrics");
    return m && metric(m->body, "voxel_renders_cancelled_total{reason=\"client_gone\"}") == 1 &&
           metric(m->body, "voxel_renders_in_flight") == 0;
  };
  EXPECT_TRUE(wait_until(cancelled, std::chrono::seconds(3)));
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(ms, 500.0) << "the render must stop within a few sample columns of the client leaving";
  // The heavy lane is free again.
  auto again = server.client().Get(
      "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=32&height=24&quality=reference");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
}
