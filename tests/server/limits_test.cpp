// Limits against a real server: concurrency (503 + Retry-After, no unbounded queue), request
// bodies too large or too slow, stalled headers, and the flyover route's frame limits.
#include <gtest/gtest.h>

#include <atomic>
#include <future>

#include "http_fixture.hpp"
#include "metrics_probe.hpp"
#include "raw_connection.hpp"

using voxel::test::expect_json_error;
using voxel::test::hills_query;

namespace {

const char* kFlyoverSpec =
    R"({"frame_count": 3, "render": {"width": 48, "height": 32, "quality": "fast", "distance": 300},
  "keyframes": [{"t": 0, "x": 150, "y": 190, "alt": 150, "pitch": -10}, {"t": 1, "x": 150, "y": 120, "alt": 160, "pitch": -10}]})";

}  // namespace

class Limits : public voxel::test::HttpSuite {};

TEST_F(Limits, BodyOverTheLimitIs413Json) {
  auto c = client();
  std::string big(100 * 1024, 'x');  // test_config: max_body_bytes = 64 KiB
  auto res = c.Post("/v1/flyover?dataset=hills", big, "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 413);
  auto j = voxel::test::parse_json(res->body);
  EXPECT_EQ(j["error"]["status"], 413) << res->body;
}

TEST_F(Limits, SlowBodyIsCutOffWith408) {
  voxel::test::Raw s(port());
  ASSERT_TRUE(s.connected());
  ASSERT_TRUE(
      s.send_text("POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  "Content-Length: 400\r\n\r\n{"));
  // test_config: body_ms = 1000, read_s = 2: each piece arrives within the read timeout, but
  // the whole body does not arrive within body_ms.
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 8; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    if (!s.send_text(std::string(10, ' '))) break;
  }
  std::string reply = s.read_until(std::chrono::seconds(10));  // until the server closes
  EXPECT_NE(reply.find("HTTP/1.1 408"), std::string::npos) << reply;
  EXPECT_NE(reply.find("\"param\":\"body\""), std::string::npos) << reply;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(8));
}

TEST_F(Limits, StalledHeadersAreDroppedAfterTheReadTimeout) {
  voxel::test::Raw s(port());
  ASSERT_TRUE(s.connected());
  // Before the send: the server's read_s runs from its first read of these bytes, which follows
  // the send; a clock started after it could lose a preemption between the two.
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(s.send_text("GET /healthz HTTP/1.1\r\nHost: x\r\n"));    // never finishes the headers
  const std::string reply = s.read_until(voxel::test::kEventTimeout);  // returns when the server closes
  const auto waited = std::chrono::steady_clock::now() - start;
  const auto waited_ms = std::chrono::duration_cast<std::chrono::milliseconds>(waited).count();
  RecordProperty("waited_ms", int(waited_ms));  // in --gtest_output=xml: the margin's measurements
  // The read timeout, and nothing else, ended it: the front's 408 naming read_s, then its close.
  EXPECT_EQ(reply.rfind("HTTP/1.1 408", 0), 0u) << reply;
  EXPECT_NE(reply.find("within read_s = 2 s"), std::string::npos) << reply;
  EXPECT_TRUE(s.closed_by_server()) << "still open after " << waited_ms << " ms";
  // test_config: read_s = 2: never before it; after it, the poll thread's wake-up and this
  // thread's, which a loaded 2-core machine under ctest -j2 once stretched past 3 s (the old
  // bound, 5 s); 8 s of slack is room for that, and a server that forgot the timeout still fails.
  EXPECT_GE(waited_ms, 2000) << "dropped before read_s";
  EXPECT_LT(waited_ms, 10000) << "server kept a stalled connection open";
}

TEST_F(Limits, HugeHeaderOrUriIsRefused) {
  auto c = client();
  std::string long_uri = "/v1/render?dataset=" + std::string(20000, 'a');
  auto res = c.Get(long_uri.c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 414);
  EXPECT_EQ(voxel::test::parse_json(res->body)["error"]["status"], 414) << res->body;
}

TEST_F(Limits, FlyoverStreamsAZipOfFrames) {
  auto c = client();
  auto res = c.Post("/v1/flyover?dataset=hills", kFlyoverSpec, "application/json");
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  EXPECT_EQ(res->get_header_value("Content-Type"), "application/zip");
  EXPECT_EQ(res->get_header_value("X-Voxel-Frames"), "3");
  ASSERT_GT(res->body.size(), 100u);
  EXPECT_EQ(res->body.substr(0, 2), "PK");
  // A frame range gives a smaller archive.
  auto part = c.Post("/v1/flyover?dataset=hills&frames=1-1", kFlyoverSpec, "application/json");
  ASSERT_TRUE(part);
  ASSERT_EQ(part->status, 200) << part->body;
  EXPECT_LT(part->body.size(), res->body.size());
}

TEST_F(Limits, FlyoverErrorsAreJson) {
  auto c = client();
  expect_json_error(c.Post("/v1/flyover", kFlyoverSpec, "application/json"), 400, "dataset", "no dataset");
  expect_json_error(c.Post("/v1/flyover?dataset=nope", kFlyoverSpec, "application/json"), 404, "dataset", "unknown");
  expect_json_error(c.Post("/v1/flyover?dataset=hills", "{not json", "application/json"), 400, "body", "bad json");
  expect_json_error(c.Post("/v1/flyover?dataset=hills", R"({"frame_count": 3})", "application/json"), 400, "/keyframes",
                    "no keyframes");
  expect_json_error(c.Post("/v1/flyover?dataset=hills&frames=2-9", kFlyoverSpec, "application/json"), 400, "frames",
                    "range");
  // Past the library's own cap (10000 frames) the spec itself is refused.
  std::string huge = std::string(kFlyoverSpec).replace(std::string(kFlyoverSpec).find("3"), 1, "100000");
  expect_json_error(c.Post("/v1/flyover?dataset=hills", huge, "application/json"), 400, "/frame_count", "huge");
}

// The server's frame limit (max_flyover_frames, 600) counts the frames asked, not the whole path:
// a 2000-frame path (between the server's 600 and the library's 10000) serves frames=0-5.
TEST_F(Limits, FlyoverFrameLimitCountsTheFramesAsked) {
  auto c = client();
  const std::string many = std::string(kFlyoverSpec).replace(std::string(kFlyoverSpec).find("3"), 1, "2000");
  auto part = c.Post("/v1/flyover?dataset=hills&frames=0-5", many, "application/json");
  ASSERT_TRUE(part);
  ASSERT_EQ(part->status, 200) << part->body;
  EXPECT_EQ(part->get_header_value("X-Voxel-Frames"), "2000");
  EXPECT_EQ(part->body.substr(0, 2), "PK");
  auto whole = c.Post("/v1/flyover?dataset=hills", many, "application/json");
  ASSERT_TRUE(whole);
  expect_json_error(whole, 413, "body", "the whole path");
  EXPECT_NE(whole->body.find("2000 frames asked"), std::string::npos) << whole->body;
  EXPECT_NE(whole->body.find("600"), std::string::npos) << whole->body;  // names the limit
  auto wide = c.Post("/v1/flyover?dataset=hills&frames=100-700", many, "application/json");
  ASSERT_TRUE(wide);
  expect_json_error(wide, 413, "frames", "601 frames");
  EXPECT_NE(wide->body.find("601 frames asked"), std::string::npos) << wide->body;
}

TEST(Concurrency, PastTheLimitAnswers503WithRetryAfter) {
  voxel::test::TempDir dir;
  auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
  config.limits.max_concurrent_renders = 1;
  config.limits.max_queued_renders = 0;
  // Not a test of the heavy lane's deadline (10 s): under the sanitizers on a busy 2-core machine
  // a reference render here took longer and answered 504.
  config.lanes.heavy.deadline_ms = 120000;
  voxel::test::LiveServer server(config);
  // A slow render (reference quality) holds the only slot while the others arrive.
  const std::string slow =
      "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=320&height=240&quality=reference";
  constexpr int kRequests = 6;
  std::vector<std::future<std::pair<int, std::string>>> replies;
  for (int i = 0; i < kRequests; ++i)
    replies.push_back(std::async(std::launch::async, [&, i] {
      auto c = server.client();
      auto r = c.Get((slow + "&fov=" + std::to_string(80 + i)).c_str());
      if (!r) return std::make_pair(-1, std::string());
      return std::make_pair(r->status, r->status == 503 ? r->get_header_value("Retry-After") + "|" + r->body : "");
    }));
  int ok = 0, busy = 0;
  for (auto& f : replies) {
    auto [status, detail] = f.get();
    if (status == 200) ++ok;
    if (status == 503) {
      ++busy;
      EXPECT_EQ(detail.substr(0, 2), "1|") << detail;
      EXPECT_NE(detail.find("\"status\":503"), std::string::npos) << detail;
    }
    EXPECT_TRUE(status == 200 || status == 503) << status;
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(busy, 1);
  auto m = server.client().Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_NE(m->body.find("voxel_renders_rejected_total " + std::to_string(busy)), std::string::npos) << m->body;
}

// One slot and room for four waiting: three slow renders at once must run one at a time, the
// other two seen waiting (the voxel_renders_waiting gauge) while one is in flight, and all served.
// A server that ignored the slot would show three in flight and none waiting, and fail here.
TEST(Concurrency, BoundedQueueWaitsThenServes) {
  voxel::test::TempDir dir;
  auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
  config.limits.max_concurrent_renders = 1;
  config.limits.max_queued_renders = 4;
  // No wait or deadline may be the reason a request fails here, however slow the machine.
  config.limits.queue_wait_ms = 600000;
  config.lanes.heavy.max_queued = 4;
  config.lanes.heavy.queue_wait_ms = 600000;
  config.lanes.heavy.deadline_ms = 600000;
  voxel::test::LiveServer server(config);
  const std::string slow =
      "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=320&height=240&quality=reference";
  constexpr int kRequests = 3;
  std::vector<std::future<std::pair<int, double>>> replies;
  for (int i = 0; i < kRequests; ++i)
    replies.push_back(std::async(std::launch::async, [&, i] {
      auto c = server.client();
      c.set_read_timeout(std::chrono::seconds(600));
      auto r = c.Get((slow + "&fov=" + std::to_string(60 + i)).c_str());
      if (!r || r->status != 200) return std::make_pair(r ? r->status : -1, -1.0);
      return std::make_pair(r->status, std::stod(r->get_header_value("X-Voxel-Queue-Ms")));
    }));
  double most_in_flight = 0;
  const bool queued = voxel::test::wait_until([&] {
    auto m = server.client().Get("/metrics");
    if (!m) return false;
    const double running = voxel::test::metric(m->body, "voxel_renders_in_flight");
    most_in_flight = std::max(most_in_flight, running);
    return running == 1 && voxel::test::metric(m->body, "voxel_renders_waiting") == kRequests - 1;
  });
  EXPECT_TRUE(queued) << "never saw one render in flight and " << kRequests - 1 << " waiting";
  int waited = 0;
  for (auto& f : replies) {
    auto [status, queue_ms] = f.get();
    EXPECT_EQ(status, 200);
    if (queue_ms > 0) ++waited;
  }
  EXPECT_LE(most_in_flight, 1) << "the one render slot was exceeded";
  EXPECT_GE(waited, kRequests - 1) << "X-Voxel-Queue-Ms: the requests behind the first should have waited";
  EXPECT_EQ(voxel::test::server_metric(server, "voxel_render_queue_seconds_count"), kRequests);
  EXPECT_EQ(voxel::test::server_metric(server, "voxel_renders_waiting"), 0);
}
