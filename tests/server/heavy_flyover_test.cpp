// Heavy flyovers (issue 31, item 2): POST /v1/flyover goes through the heavy lane by the cost of a
// frame, at its priority and deadline, and stops inside a frame when its client leaves. Fails on
// the server whose flyovers held a global render slot for the whole stream and looked for a gone
// client only between frames (no cancellation was ever counted).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "metrics_probe.hpp"
#include "raw_connection.hpp"
#include "server_test_support.hpp"

namespace {

using namespace std::chrono_literals;
using voxel::test::Raw;

const char* kFastView = "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=64&height=48&quality=fast";
const char* kClientGone = "voxel_renders_cancelled_total{reason=\"client_gone\"}";
const char* kDeadline = "voxel_renders_cancelled_total{reason=\"deadline\"}";

// A periodic hills dataset and a server with one render slot in all, tuned further by `tune`.
struct FlyoverServer {
  voxel::test::TempDir dir;
  std::unique_ptr<voxel::test::LiveServer> live;
  explicit FlyoverServer(const std::function<void(voxel::ServerConfig&)>& tune = {}) {
    voxel::test::write_hills_datasets(dir);
    const std::string manifest = dir / "datasets/hills/manifest.json";
    auto j = voxel::test::parse_json([&] {
      std::ifstream f(manifest);
      return std::string(std::istreambuf_iterator<char>(f), {});
    }());
    j["periodic"] = true;
    std::ofstream(manifest) << j.dump(1);
    auto config = voxel::test::test_config(dir / "datasets");
    config.threads = 4;
    config.limits.max_concurrent_renders = 1;
    config.limits.max_queued_renders = 0;
    config.lanes.heavy.deadline_ms = 120000;  // only the client's leaving stops these frames
    if (tune) tune(config);
    live = std::make_unique<voxel::test::LiveServer>(config);
  }
  int port() const { return live->port(); }
  double metric(const std::string& series) const { return voxel::test::server_metric(*live, series); }
};

// `frames` reference frames of width x height: each takes seconds with one render thread.
std::string reference_spec(int frames, int width, int height) {
  return R"({"frame_count": )" + std::to_string(frames) + R"(, "render": {"width": )" + std::to_string(width) +
         R"(, "height": )" + std::to_string(height) + R"(, "quality": "reference", "distance": 300},
    "keyframes": [{"t": 0, "x": 10, "y": 10, "alt": 300, "pitch": -10}, {"t": 1, "x": 900, "y": 700, "alt": 300, "pitch": -10}]})";
}

std::string flyover_request(const std::string& spec) {
  return "POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
         std::to_string(spec.size()) + "\r\n\r\n" + spec;
}

// Starts the flyover on `r` and waits for its response head (the stream has begun).
void start_flyover(Raw& r, const std::string& spec) {
  ASSERT_TRUE(r.connected());
  ASSERT_TRUE(r.send_text(flyover_request(spec)));
  const std::string head = r.read_head(voxel::test::kEventTimeout);
  ASSERT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << head.substr(0, 300);
}

}  // namespace

TEST(Hardening, FastRendersAnswerWhileAHeavyFlyoverRuns) {
  FlyoverServer s;
  Raw r(s.port());
  start_flyover(r, reference_spec(4, 640, 480));
  // The only render slot is free: the flyover holds the heavy lane, not the server-wide slot.
  httplib::Client c("127.0.0.1", s.port());
  c.set_read_timeout(voxel::test::kEventTimeout);
  for (int i = 0; i < 3; ++i) {
    auto res = c.Get(kFastView);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << res->body;
  }
  // A second heavy flyover finds the heavy lane taken (its cost alone exceeds max_cost): 503.
  auto second = c.Post("/v1/flyover?dataset=hills", reference_spec(4, 640, 480), "application/json");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 503) << second->body;
}

TEST(Hardening, AFlyoverWhoseClientLeftStopsInsideItsFrame) {
  FlyoverServer s([](voxel::ServerConfig& c) { c.lanes.heavy.max_queued = 0; });
  ASSERT_EQ(s.metric(kClientGone), 0);
  {
    Raw r(s.port());
    // Frame 0 takes seconds (1000 x 1000 reference, one thread); the client leaves 300 ms into
    // it. Only a check inside the frame counts a cancelled render: one between frames stops the
    // stream as a ZIP error instead.
    start_flyover(r, reference_spec(2, 1000, 1000));
    std::this_thread::sleep_for(300ms);
  }  // the client leaves mid-frame
  EXPECT_TRUE(voxel::test::wait_until([&] { return s.metric(kClientGone) == 1; }))
      << "the frame of a gone client was not cancelled (cancelled by deadline: " << s.metric(kDeadline) << ")";
  // The lane is free again: a heavy render is admitted (it would be 503 with the lane held).
  httplib::Client c("127.0.0.1", s.port());
  c.set_read_timeout(voxel::test::kEventTimeout);
  auto res = c.Get("/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=32&height=24&quality=high");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
}

TEST(Hardening, AFlyoverFrameOverTheHeavyDeadlineEndsTheStreamCut) {
  FlyoverServer s([](voxel::ServerConfig& c) { c.lanes.heavy.deadline_ms = 50; });
  Raw r(s.port());
  start_flyover(r, reference_spec(3, 640, 480));
  const std::string rest = r.read_until(voxel::test::kEventTimeout);
  EXPECT_TRUE(r.closed_by_server());
  EXPECT_EQ(rest.find("\r\n0\r\n\r\n"), std::string::npos) << "a cut stream must not end with the last chunk";
  EXPECT_EQ(s.metric(kDeadline), 1);
}

// A streamed flyover is counted in /metrics when its stream ends (issue 31): a cut one under the
// status of its cut, not the 200 its head said. Fails on the server that counted every flyover
// 200 as its head was written.
TEST(Hardening, ACutFlyoverIsCountedAsCutInMetrics) {
  const std::string ok = "voxel_http_requests_total{route=\"/v1/flyover\",status=\"200\"}";
  const std::string deadline = "voxel_http_requests_total{route=\"/v1/flyover\",status=\"504\"}";
  const std::string gone = "voxel_http_requests_total{route=\"/v1/flyover\",status=\"499\"}";
  {
    FlyoverServer s([](voxel::ServerConfig& c) { c.lanes.heavy.deadline_ms = 50; });
    Raw r(s.port());
    start_flyover(r, reference_spec(3, 640, 480));
    r.read_until(voxel::test::kEventTimeout);
    ASSERT_TRUE(r.closed_by_server());
    EXPECT_TRUE(voxel::test::wait_until([&] { return s.metric(deadline) == 1; })) << s.metric(deadline);
    EXPECT_EQ(s.metric(ok), -1);
  }
  FlyoverServer s([](voxel::ServerConfig& c) { c.lanes.heavy.max_queued = 0; });
  {
    Raw r(s.port());
    start_flyover(r, reference_spec(2, 1000, 1000));
    std::this_thread::sleep_for(300ms);
  }  // the client leaves mid-frame
  EXPECT_TRUE(voxel::test::wait_until([&] { return s.metric(gone) == 1; })) << s.metric(gone);
  EXPECT_EQ(s.metric(ok), -1);
  // Whole streams are counted 200 even when their clients close the moment the last chunk has
  // arrived: the server counts after writing that chunk, and once asked whether the socket was
  // still writable, which a quick client had closed by then (counted 499, some of the time;
  // 20 clients make that likely).
  const std::string fast =
      R"({"frame_count": 2, "render": {"width": 32, "height": 24, "quality": "fast", "distance": 300},
    "keyframes": [{"t": 0, "x": 10, "y": 10, "alt": 300, "pitch": -10}, {"t": 1, "x": 20, "y": 10, "alt": 300, "pitch": -10}]})";
  constexpr int kWhole = 20;
  const std::string last_chunk = "\r\n0\r\n\r\n";
  for (int i = 0; i < kWhole; ++i) {
    Raw r(s.port());
    ASSERT_TRUE(r.send_text(flyover_request(fast)));
    const std::string all = r.read_until_text(last_chunk, voxel::test::kEventTimeout);
    ASSERT_EQ(all.rfind("HTTP/1.1 200", 0), 0u) << all.substr(0, 300);
    ASSERT_TRUE(all.size() > last_chunk.size() && all.ends_with(last_chunk)) << "stream " << i << " did not end whole";
  }  // each client closes as soon as its last chunk has arrived
  EXPECT_TRUE(voxel::test::wait_until([&] { return s.metric(ok) == kWhole; }))
      << s.metric(ok) << " of " << kWhole << " whole streams counted 200 (499: " << s.metric(gone) - 1 << ")";
}
