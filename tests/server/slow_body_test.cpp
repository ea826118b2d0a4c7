// Slow bodies (issue 31, item 4): a body of known length waits in the poll thread until it is
// whole, at a minimum upload rate, so connections trickling their bodies hold no worker. Fails on
// the front that handed a connection to a worker once its head had arrived (60 such connections
// from one address held every worker, and /healthz went unanswered, for body_ms).
#include <gtest/gtest.h>

#include <filesystem>

#include "metrics_probe.hpp"
#include "raw_connection.hpp"
#include "server_test_support.hpp"

namespace {

using namespace std::chrono_literals;
using voxel::test::Raw;

struct SlowBodyServer {
  voxel::test::TempDir dir;
  std::unique_ptr<voxel::test::LiveServer> live;
  SlowBodyServer() {
    auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
    config.threads = 4;
    config.timeouts.body_ms = 60000;  // only the minimum rate can end a trickling body soon
    config.limits.max_body_bytes = 200000;
    live = std::make_unique<voxel::test::LiveServer>(config);
  }
  int port() const { return live->port(); }
};

// A two-frame flyover small enough to render at once: the body the piecewise tests send.
const char* kSmallFlyover =
    R"({"frame_count": 2, "render": {"width": 32, "height": 24, "quality": "fast", "distance": 300},
    "keyframes": [{"t": 0, "x": 150, "y": 150, "alt": 300, "pitch": -10}, {"t": 1, "x": 160, "y": 150, "alt": 300, "pitch": -10}]})";

std::string post_head(std::size_t length) {
  return "POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: " +
         std::to_string(length) + "\r\n\r\n";
}

// 60 connections from one address, each having sent `start` (a head and the first byte of its body).
std::vector<std::unique_ptr<Raw>> sixty_slow_bodies(int port, const std::string& start) {
  std::vector<std::unique_ptr<Raw>> slow;
  for (int i = 0; i < 60; ++i) {
    slow.push_back(std::make_unique<Raw>(port));
    EXPECT_TRUE(slow.back()->send_text(start)) << "connection " << i;
  }
  return slow;
}

// Three /healthz probes, each answered 200 within read_timeout_s.
void expect_healthz_answers(int port, int read_timeout_s, const std::string& behind) {
  for (int i = 0; i < 3; ++i) {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(read_timeout_s);
    auto res = c.Get("/healthz");
    ASSERT_TRUE(res) << "probe " << i << " unanswered behind " << behind;
    EXPECT_EQ(res->status, 200);
  }
}

}  // namespace

TEST(Hardening, SixtySlowBodiesFromOneAddressDoNotStopHealthz) {
  SlowBodyServer s;
  auto slow = sixty_slow_bodies(s.port(), post_head(100000) + "{");
  // Every probe answered while the 60 bodies are still arriving (4 workers: a server whose
  // workers they held would answer none until body_ms = 60 s had passed).
  expect_healthz_answers(s.port(), int(voxel::test::kEventTimeout.count()), "60 slow bodies");
  for (auto& r : slow) EXPECT_FALSE(r->closed_by_server());
}

TEST(Hardening, ABodyBelowTheMinimumRateIs408) {
  SlowBodyServer s;
  Raw r(s.port());
  // 20 000 bytes at 8192 bytes/s may take 1 s + 2.4 s; one byte arrives, then nothing.
  ASSERT_TRUE(r.send_text(post_head(20000) + "{"));
  const std::string reply = r.read_until(voxel::test::kEventTimeout);
  EXPECT_EQ(reply.rfind("HTTP/1.1 408", 0), 0u) << reply;
  EXPECT_NE(reply.find("\"param\":\"body\""), std::string::npos) << reply;
  EXPECT_TRUE(r.closed_by_server());
}

TEST(Hardening, AWholeBodyArrivingInPiecesIsServed) {
  SlowBodyServer s;
  const std::string spec = kSmallFlyover;
  Raw r(s.port());
  ASSERT_TRUE(r.send_text(post_head(spec.size()) + spec.substr(0, 10)));
  std::this_thread::sleep_for(100ms);  // the rest in another segment
  ASSERT_TRUE(r.send_text(spec.substr(10)));
  const std::string head = r.read_head(voxel::test::kEventTimeout);
  EXPECT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << head;
}

// Chunked bodies (issue 31's third pass): they wait in the poll thread as bodies of known length
// do, at the same minimum rate, their framing checked as it arrives. Fails on the front that gave
// a chunked body to a worker at once (60 such connections held the 4 workers for read_s each, in
// turn: /healthz unanswered within 5 s; 60 / 4 x read_s 2 s = 30 s).
namespace {

const char* kChunkedHead =
    "POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
    "Transfer-Encoding: chunked\r\n\r\n";

std::string chunk(const std::string& data) {
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", data.size());
  return size + data + "\r\n";
}

}  // namespace

TEST(Hardening, SixtySlowChunkedBodiesDoNotStopHealthz) {
  SlowBodyServer s;
  auto slow = sixty_slow_bodies(s.port(), kChunkedHead + chunk("{"));
  // 5 s: several times what a probe takes on a loaded machine, a sixth of the old wait.
  expect_healthz_answers(s.port(), 5, "60 slow chunked bodies");
  // Each gets the front's 408 (one byte, then nothing: below 8192 B/s after the first second).
  for (auto& r : slow) {
    const std::string reply = r->read_until(voxel::test::kEventTimeout);
    EXPECT_EQ(reply.rfind("HTTP/1.1 408", 0), 0u) << reply;
    EXPECT_NE(reply.find("\"param\":\"body\""), std::string::npos) << reply;
  }
}

TEST(Hardening, AChunkedBodyArrivingInPiecesIsServed) {
  SlowBodyServer s;
  const std::string spec = kSmallFlyover;
  Raw r(s.port());
  ASSERT_TRUE(r.send_text(kChunkedHead + chunk(spec.substr(0, 10)) + "1"));  // a chunk-size line cut
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(r.send_text("0;ext=1\r\n" + spec.substr(10, 16) + "\r"));  // its data's CRLF cut
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(r.send_text("\n" + chunk(spec.substr(26)) + "0\r\n"));
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(r.send_text("\r\nGET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"));  // and one pipelined after it
  const std::string all = r.read_until_text("\r\n0\r\n\r\nHTTP/1.1 200", voxel::test::kEventTimeout);
  EXPECT_EQ(all.rfind("HTTP/1.1 200", 0), 0u) << all.substr(0, 300);
  EXPECT_NE(all.find("\r\n0\r\n\r\nHTTP/1.1 200"), std::string::npos) << "the pipelined /healthz after the flyover";
}

// Framing that httplib would read otherwise than the front (a "+5" or "0x5" size, a bare LF, data
// not followed by CRLF: httplib ended the body there and read the rest as a request) or not at
// all (trailer fields): one 400 from the front, the connection closed, nothing behind it served.
TEST(Hardening, MalformedChunkedFramingIs400AndCloses) {
  SlowBodyServer s;
  const std::string hidden = "GET /v1/datasets HTTP/1.1\r\nHost: x\r\n\r\n";
  for (const std::string body : {"+2\r\n{}\r\n0\r\n\r\n", "0x2\r\n{}\r\n0\r\n\r\n", "2\n{}\r\n0\r\n\r\n", "2\r\n{}",
                                 "2 \r\n{}\r\n0\r\n\r\n", "0\r\nX-Trailer: 1\r\n\r\n", "1000000000000000\r\n"}) {
    Raw r(s.port());
    ASSERT_TRUE(r.send_text(kChunkedHead + body + hidden));
    const std::string reply = r.read_until(voxel::test::kEventTimeout);
    EXPECT_EQ(reply.rfind("HTTP/1.1 400", 0), 0u) << body << ": " << reply.substr(0, 200);
    EXPECT_EQ(Raw::count(reply, "HTTP/1.1 "), 1) << body;
    EXPECT_TRUE(r.closed_by_server()) << body;
  }
}
