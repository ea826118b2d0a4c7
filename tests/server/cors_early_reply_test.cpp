// Replies the front gives before any route (400, 413, 431) follow cors.allowed_origins as every
// other reply does: an allowed Origin echoed with Vary: Origin, any other none, "*" only when the
// config says "*". Fails on the front that wrote "Access-Control-Allow-Origin: *" into every early
// reply whatever the config.
#include <gtest/gtest.h>

#include "metrics_probe.hpp"
#include "raw_connection.hpp"
#include "server_test_support.hpp"

namespace {

using voxel::test::Raw;

// The reply of a server on 127.0.0.1 to the raw request `text` (the server closes after an early reply).
std::string early_reply(int port, const std::string& text) {
  Raw r(port);
  EXPECT_TRUE(r.send_text(text));
  return r.read_until(voxel::test::kEventTimeout);
}

// The value of header `name` in a raw reply's head ("" when absent).
std::string header(const std::string& reply, const std::string& name) {
  const std::string head = reply.substr(0, reply.find("\r\n\r\n"));
  const auto at = head.find("\r\n" + name + ": ");
  if (at == std::string::npos) return "";
  const auto start = at + name.size() + 4;
  return head.substr(start, head.find("\r\n", start) - start);
}

// Requests the front refuses itself, each with `origin`: a GET with a body (400), a body over
// max_body_bytes (413), a head over max_header_bytes (431); the expected status first.
std::vector<std::pair<std::string, std::string>> early_requests(const std::string& origin) {
  const std::string o = "Origin: " + origin + "\r\n";
  return {
      {"400", "GET /v1/datasets HTTP/1.1\r\nHost: x\r\n" + o + "Content-Length: 5\r\n\r\nhello"},
      {"413", "POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\n" + o + "Content-Length: 10000000\r\n\r\n"},
      {"431", "GET /v1/datasets HTTP/1.1\r\nHost: x\r\n" + o + "X-Pad: " + std::string(70000, 'a') + "\r\n\r\n"},
  };
}

}  // namespace

TEST(Cors, EarlyRepliesFollowTheConfiguredOrigins) {
  voxel::test::TempDir dir;
  auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
  config.cors.allowed_origins = {"https://good.example"};
  voxel::test::LiveServer server(config);
  for (const auto& [status, text] : early_requests("https://good.example")) {
    const std::string reply = early_reply(server.port(), text);
    ASSERT_EQ(reply.rfind("HTTP/1.1 " + status, 0), 0u) << reply.substr(0, 300);
    EXPECT_EQ(header(reply, "Access-Control-Allow-Origin"), "https://good.example") << status;
    EXPECT_NE(header(reply, "Vary").find("Origin"), std::string::npos) << status;
  }
  for (const auto& [status, text] : early_requests("https://evil.example")) {
    const std::string reply = early_reply(server.port(), text);
    ASSERT_EQ(reply.rfind("HTTP/1.1 " + status, 0), 0u) << reply.substr(0, 300);
    EXPECT_EQ(header(reply, "Access-Control-Allow-Origin"), "") << status << ": " << reply.substr(0, 300);
  }
  // No Origin at all: no Access-Control-Allow-Origin either (the normal replies' rule).
  const std::string bare =
      early_reply(server.port(), "GET /v1/datasets HTTP/1.1\r\nHost: x\r\nContent-Length: 1\r\n\r\nx");
  ASSERT_EQ(bare.rfind("HTTP/1.1 400", 0), 0u) << bare.substr(0, 300);
  EXPECT_EQ(header(bare, "Access-Control-Allow-Origin"), "");
}

TEST(Cors, EarlyRepliesAllowAnyOriginOnlyWhenConfigured) {
  voxel::test::TempDir dir;
  auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));  // allowed_origins {"*"}
  voxel::test::LiveServer server(config);
  for (const auto& [status, text] : early_requests("https://any.example")) {
    const std::string reply = early_reply(server.port(), text);
    ASSERT_EQ(reply.rfind("HTTP/1.1 " + status, 0), 0u) << reply.substr(0, 300);
    EXPECT_EQ(header(reply, "Access-Control-Allow-Origin"), "*") << status;
  }
}
