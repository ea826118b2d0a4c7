// Attacks against a real server on 127.0.0.1 (issue 11): slow and idle clients, header floods,
// pipelining, bodies too large or too slow, connection caps. Each waits on what happened (a reply,
// a close, a freed render slot) within one generous timeout (kEventTimeout), never on a wall-clock
// limit, and fails on a server whose workers can be held by a connection that has not sent a whole
// head.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <future>

#include "http_fixture.hpp"
#include "metrics_probe.hpp"
#include "raw_connection.hpp"
#include "voxel/render/dataset.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using voxel::test::Raw;
using voxel::test::rss_kib;

// GET /healthz on a fresh connection: the time it took, or nullopt when it failed (or took longer
// than the one generous timeout).
std::optional<double> probe_ms(int port, std::chrono::seconds timeout = voxel::test::kEventTimeout) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(timeout);
  c.set_read_timeout(timeout);
  auto t0 = Clock::now();
  auto r = c.Get("/healthz");
  if (!r || r->status != 200) return std::nullopt;
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Server {
  voxel::test::TempDir dir;
  std::unique_ptr<voxel::test::LiveServer> live;
  explicit Server(const std::function<void(voxel::ServerConfig&)>& tune = {}) {
    auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
    config.threads = 4;
    if (tune) tune(config);
    live = std::make_unique<voxel::test::LiveServer>(config);
  }
  int port() const { return live->port(); }
};

}  // namespace

TEST(Hardening, SlowlorisConnectionsDoNotStopHealthProbes) {
  Server s;
  // 50 connections sending their head a byte every 100 ms: 4 workers on a server that gives a
  // worker to each connection would all be taken.
  std::vector<std::unique_ptr<Raw>> slow;
  for (int i = 0; i < 50; ++i) slow.push_back(std::make_unique<Raw>(s.port()));
  std::atomic<bool> stop{false};
  std::thread trickle([&] {
    const std::string head = "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\r\n";
    for (std::size_t k = 0; !stop && k < head.size(); ++k) {
      for (auto& r : slow) r->send_text(head.substr(k, 1));
      std::this_thread::sleep_for(100ms);
    }
  });
  std::this_thread::sleep_for(300ms);
  // Each probe must be answered while every attacking connection is still open and unanswered
  // (the server answers them 408 only at read_s): a server whose workers they held would answer
  // the probe only after those 408s. An event order, not a wall-clock limit on the probe.
  for (int i = 0; i < 5; ++i) {
    auto ms = probe_ms(s.port());
    ASSERT_TRUE(ms) << "health probe " << i << " failed during the slowloris attack";
    for (auto& r : slow)
      ASSERT_TRUE(r->read_until(1ms).empty() && !r->closed_by_server())
          << "probe " << i << " (" << *ms << " ms) was answered only after the attack was";
  }
  stop = true;
  trickle.join();
  // test_config read_s = 2: the attack's heads never completed, so they were answered 408 and closed.
  std::string reply = slow[0]->read_until(voxel::test::kEventTimeout);
  EXPECT_NE(reply.find("HTTP/1.1 408"), std::string::npos) << reply;
}

TEST(Hardening, HeaderFloodIsRefusedWith431AndMemoryStaysBounded) {
  Server s;
  const long before = rss_kib();
  std::string line = "X-Flood: " + std::string(1000, 'a') + "\r\n";
  std::string chunk;
  for (int i = 0; i < 1000; ++i) chunk += line;  // ~1 MB
  std::vector<std::future<std::string>> floods;
  for (int k = 0; k < 8; ++k)
    floods.push_back(std::async(std::launch::async, [&] {
      Raw r(s.port());
      r.send_text("GET /healthz HTTP/1.1\r\nHost: x\r\n");
      for (int i = 0; i < 13 && r.send_text(chunk); ++i) {
      }  // ~13 MB of headers, until the server closes
      return r.read_until(voxel::test::kEventTimeout);
    }));
  for (auto& f : floods) {
    std::string reply = f.get();
    EXPECT_NE(reply.find("HTTP/1.1 431"), std::string::npos) << reply.substr(0, 200);
  }
  const long grown_mib = (rss_kib() - before) / 1024;
  EXPECT_LT(grown_mib, 64) << "8 x 13 MB of headers grew the process by " << grown_mib << " MiB";
  EXPECT_TRUE(probe_ms(s.port()));
}

namespace {

// The server's timeouts (slow_timeouts) lie far beyond the tests' one generous wait
// (kEventTimeout): a reply that depended on one of them passing (a body or head deadline, the
// keep-alive's end) cannot arrive within the wait, so an event seen within it happened at once.
constexpr int kSlowTimeoutS = 600;
static_assert(std::chrono::seconds(kSlowTimeoutS) > 10 * voxel::test::kEventTimeout);
void slow_timeouts(voxel::ServerConfig& c) {
  c.timeouts.read_s = kSlowTimeoutS;
  c.timeouts.keep_alive_s = kSlowTimeoutS;
  c.timeouts.body_ms = kSlowTimeoutS * 1000;
}

}  // namespace

// All three answered, in order, and the connection closed after the third (Connection: close),
// with no timeout left to pass: a server that answered a pipelined request only once more bytes or
// a timeout came would still be waiting.
TEST(Hardening, PipelinedRequestsAreAllAnsweredInOrder) {
  Server s(slow_timeouts);
  Raw r(s.port());
  ASSERT_TRUE(
      r.send_text("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"
                  "GET /v1/nope HTTP/1.1\r\nHost: x\r\n\r\n"
                  "GET /readyz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
  std::string reply = r.read_until(voxel::test::kEventTimeout, 3);
  if (!r.closed_by_server()) reply += r.read_until(voxel::test::kEventTimeout);
  EXPECT_TRUE(r.closed_by_server()) << "Connection: close on the third request was not honoured";
  ASSERT_EQ(Raw::count(reply, "HTTP/1.1 "), 3) << reply;
  auto first = reply.find("HTTP/1.1 200"), second = reply.find("HTTP/1.1 404"), third = reply.rfind("HTTP/1.1 200");
  EXPECT_TRUE(first < second && second < third) << reply;
  EXPECT_NE(reply.find("\"status\":\"ready\""), std::string::npos) << reply;
}

// The body is never sent and its deadline is kSlowTimeoutS: a 413 (not a 408) and the close within
// the wait are the server's answer to the head alone.
TEST(Hardening, HugeContentLengthIs413AtOnceWithoutReadingTheBody) {
  Server s(slow_timeouts);
  for (const char* length : {"1000000000", "1000000000000"}) {
    Raw r(s.port());
    ASSERT_TRUE(r.send_text(std::string("POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\n"
                                        "Content-Type: application/json\r\nContent-Length: ") +
                            length + "\r\n\r\n{"));
    std::string reply = r.read_until(voxel::test::kEventTimeout);
    EXPECT_TRUE(r.closed_by_server()) << length;
    EXPECT_NE(reply.find("HTTP/1.1 413"), std::string::npos) << reply;
    EXPECT_NE(reply.find("max_body_bytes"), std::string::npos) << reply;
    EXPECT_NE(reply.find("Connection: close"), std::string::npos) << reply;
  }
}

// The body deadline alone is short (body_ms 1000; the other timeouts kSlowTimeoutS): a 408 within
// the wait is that deadline's.
TEST(Hardening, StalledBodyIs408AfterTheBodyDeadline) {
  Server s([](voxel::ServerConfig& c) {
    slow_timeouts(c);
    c.timeouts.body_ms = 1000;
  });
  Raw r(s.port());
  ASSERT_TRUE(
      r.send_text("POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  "Content-Length: 400\r\n\r\n{"));
  std::string reply = r.read_until(voxel::test::kEventTimeout);
  EXPECT_NE(reply.find("HTTP/1.1 408"), std::string::npos) << reply;
  EXPECT_NE(reply.find("\"param\":\"body\""), std::string::npos) << reply;
}

TEST(Hardening, IdleKeepAliveConnectionsDoNotStarveOthers) {
  Server s([](voxel::ServerConfig& c) { c.timeouts.keep_alive_s = 10; });
  std::vector<std::unique_ptr<Raw>> idle;
  for (int i = 0; i < 20; ++i) {
    idle.push_back(std::make_unique<Raw>(s.port()));
    idle.back()->send_text("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
  }
  for (auto& r : idle) ASSERT_NE(r->read_until(voxel::test::kEventTimeout, 1).find("HTTP/1.1 200"), std::string::npos);
  // Each probe must be answered while all 20 idle connections are still open (keep_alive_s 10):
  // a server whose workers they held would answer it only once they were closed.
  for (int i = 0; i < 5; ++i) {
    auto ms = probe_ms(s.port());
    ASSERT_TRUE(ms) << "request " << i << " failed with 20 idle keep-alive connections open";
    for (auto& r : idle)
      ASSERT_TRUE(r->read_until(1ms).empty() && !r->closed_by_server())
          << "request " << i << " (" << *ms << " ms) was answered only after the idle connections closed";
  }
  // The idle ones still work.
  idle[0]->send_text("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_NE(idle[0]->read_until(voxel::test::kEventTimeout, 1).find("HTTP/1.1 200"), std::string::npos);
}

// One worker, keep-alive of kSlowTimeoutS: each connection must be closed within the wait (a
// worker kept on it would close it only at the keep-alive's end), and the worker is free for the
// next connection and the probe after the three.
TEST(Hardening, MalformedRequestWithConnectionCloseIsClosedAtOnce) {
  Server s([](voxel::ServerConfig& c) {
    slow_timeouts(c);
    c.threads = 1;
  });
  for (int i = 0; i < 3; ++i) {
    Raw r(s.port());
    ASSERT_TRUE(r.send_text("BREW /pot HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"));
    std::string reply = r.read_until(voxel::test::kEventTimeout);
    EXPECT_TRUE(r.closed_by_server()) << "the only worker was held after an error reply";
    EXPECT_NE(reply.find("HTTP/1.1 400"), std::string::npos) << reply;
  }
  EXPECT_TRUE(probe_ms(s.port()));
}

TEST(Hardening, ConnectionsPerClientAddressAreCapped) {
  Server s([](voxel::ServerConfig& c) { c.limits.max_connections_per_client = 4; });
  std::vector<std::unique_ptr<Raw>> held;
  for (int i = 0; i < 4; ++i) held.push_back(std::make_unique<Raw>(s.port(), "127.0.0.2"));
  std::this_thread::sleep_for(100ms);  // accepted
  Raw extra(s.port(), "127.0.0.2");
  std::string reply = extra.read_until(voxel::test::kEventTimeout);
  EXPECT_NE(reply.find("HTTP/1.1 503"), std::string::npos) << reply;
  EXPECT_NE(reply.find("max_connections_per_client"), std::string::npos) << reply;
  // Another address is not affected.
  EXPECT_TRUE(probe_ms(s.port()));
}

TEST(Hardening, ErrorMessagesKeepNulAndInvalidUtf8Visible) {
  Server s;
  httplib::Client c("127.0.0.1", s.port());
  auto r = c.Get("/v1/render?dataset=%c0%ae&x=1&y=1&alt=1");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  auto j = voxel::test::parse_json(r->body);
  EXPECT_EQ(j["error"]["param"], "dataset") << r->body;
  EXPECT_NE(r->body.find("\\\\xC0\\\\xAE"), std::string::npos) << r->body;
  r = c.Get("/v1/render?dataset=hills&x=1&y=1&alt=1&quality=fa%00st");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_NE(r->body.find("fa\\\\x00st"), std::string::npos) << r->body;
}

namespace {

// The generated hills, made periodic (a flyover may then fly any distance).
void make_periodic(const std::string& dataset_dir) {
  auto path = dataset_dir + "/manifest.json";
  auto j = voxel::test::parse_json([&] {
    std::ifstream f(path);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }());
  j["periodic"] = true;
  std::ofstream(path) << j.dump(1);
}

// The most frames a flyover path may have (the library's cap, 10000): minutes of rendering at the
// sizes below in every test, far beyond the one wait.
constexpr int kLongFlyoverFrames = 10000;

std::string long_path_spec(int frames, const std::string& quality, int width, int height) {
  return R"({"frame_count": )" + std::to_string(frames) + R"(, "render": {"width": )" + std::to_string(width) +
         R"(, "height": )" + std::to_string(height) + R"(, "quality": ")" + quality + R"(", "distance": 300},
    "keyframes": [{"t": 0, "x": 10, "y": 10, "alt": 300, "pitch": -10}, {"t": 1, "x": 1e8, "y": 7e7, "alt": 300, "pitch": -10}]})";
}

}  // namespace

TEST(Hardening, FlyoverPlanningCostDoesNotGrowWithPathLength) {
  Server s([](voxel::ServerConfig& c) { make_periodic(c.datasets + "/hills"); });
  httplib::Client c("127.0.0.1", s.port());
  // Before the bound: 222 s of CPU for a path 1e8 cells long (clearance sampling ~ length^2), far
  // beyond the one wait.
  c.set_read_timeout(voxel::test::kEventTimeout);
  auto r = c.Post("/v1/flyover?dataset=hills", long_path_spec(2, "fast", 32, 24), "application/json");
  ASSERT_TRUE(r) << "no answer within " << voxel::test::kEventTimeout.count() << " s";
  EXPECT_EQ(r->status, 200) << r->body;
}

// The flyover's frames would hold the heavy lane far longer than the one wait (10000
// `reference` frames): a `high` view (heavy lane) is served within it only if the flyover stopped.
TEST(Hardening, FlyoverStopsWhenItsClientDisconnects) {
  Server s([](voxel::ServerConfig& c) {
    make_periodic(c.datasets + "/hills");
    c.lanes.heavy.max_cost = 1;  // the flyover's frames (cost 6) run alone in the heavy lane
    c.lanes.heavy.max_queued = 0;
    c.limits.max_flyover_frames = kLongFlyoverFrames;
  });
  // Frames slow to render but small as PNGs (many per 64 KiB block): only a check before each
  // frame (or inside it) stops the work soon after the client goes.
  const std::string spec = long_path_spec(kLongFlyoverFrames, "reference", 192, 128);
  {
    Raw r(s.port());
    ASSERT_TRUE(
        r.send_text("POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                    "Content-Length: " +
                    std::to_string(spec.size()) + "\r\n\r\n" + spec));
    std::string first = r.read_head(voxel::test::kEventTimeout);  // the stream has started: the slot is taken
    ASSERT_NE(first.find("HTTP/1.1 200"), std::string::npos) << first.substr(0, 300);
  }  // disconnect mid-stream
  httplib::Client c("127.0.0.1", s.port());
  const std::string view = "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=64&height=48&quality=high";
  int status = 0;
  EXPECT_TRUE(voxel::test::wait_until([&] {
    auto res = c.Get(view.c_str());
    status = res ? res->status : -1;
    return status == 200;
  })) << "the flyover of a gone client still holds the heavy lane (last status "
      << status << ")";
}

TEST(Hardening, SigtermDuringALongFlyoverDrainsWithinDrainSAndExits0) {
  voxel::test::TempDir dir;
  voxel::test::write_hills_datasets(dir);
  make_periodic(dir / "datasets/hills");
  nlohmann::json config = {{"bind", "127.0.0.1"},          {"port", 0},
                           {"datasets", dir / "datasets"}, {"log_level", "off"},
                           {"render_threads", 1},          {"limits", {{"max_flyover_frames", kLongFlyoverFrames}}},
                           {"timeouts", {{"drain_s", 2}}}};
  std::ofstream(dir / "serve.json") << config.dump();
  voxel::test::ChildProcess serve({VOXEL_BINARY, "serve", "--config", dir / "serve.json"}, {}, dir / "serve.err");
  int port = voxel::test::start_voxel_serve(serve);
  // A stream far longer than the one wait: the process exits within it only if the drain cut it.
  const std::string spec = long_path_spec(kLongFlyoverFrames, "balanced", 1280, 720);
  Raw r(port);
  ASSERT_TRUE(
      r.send_text("POST /v1/flyover?dataset=hills HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  "Content-Length: " +
                  std::to_string(spec.size()) + "\r\n\r\n" + spec));
  std::string first = r.read_head(voxel::test::kEventTimeout);
  ASSERT_NE(first.find("HTTP/1.1 200"), std::string::npos) << first.substr(0, 300);
  std::atomic<bool> reading{true};
  std::thread reader([&] {  // a client that keeps reading, so only the drain can end the stream
    while (reading && !r.closed_by_server()) r.read_until(200ms);
  });
  serve.signal(SIGTERM);
  auto status = serve.wait(voxel::test::kEventTimeout);
  reading = false;
  reader.join();
  ASSERT_TRUE(status.has_value()) << "voxel serve did not exit: the drain did not end the stream";
  EXPECT_EQ(*status, 0);
}

namespace {

// A render of the hills (it reads level-0 and level-1 tiles).
const char* kWideView = "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=64&height=48&quality=fast";

}  // namespace

TEST(Hardening, UnreadableTilesAre500WithoutServerPaths) {
  struct Case {
    std::string name;
    std::function<void(const std::string& tile)> damage;
  };
  const std::vector<Case> cases = {
      {"truncated", [](const std::string& t) { std::filesystem::resize_file(t, 40); }},
      {"random bytes", [](const std::string& t) { std::ofstream(t, std::ios::binary) << std::string(500, '\x5a'); }},
      {"a folder",
       [](const std::string& t) {
         std::filesystem::remove(t);
         std::filesystem::create_directory(t);
       }},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    Server s;
    for (int level : {0, 1})  // every height tile: whatever the render reads fails
      for (auto& f :
           std::filesystem::directory_iterator(s.dir / ("datasets/hills/L" + std::to_string(level) + "/height")))
        c.damage(f.path().string());
    httplib::Client client("127.0.0.1", s.port());
    auto r = client.Get(kWideView);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 500) << r->body;
    auto j = voxel::test::parse_json(r->body);
    EXPECT_TRUE(j["error"]["param"].is_null()) << r->body;
    EXPECT_EQ(r->body.find(s.dir.path()), std::string::npos) << "the server's path leaked: " << r->body;
    EXPECT_NE(r->body.find("file hills/L"), std::string::npos) << r->body;  // relative to the datasets folder
  }
}

// Root reads a mode-000 folder, so under root (as in CI) `voxel serve` runs as nobody (setpriv),
// with the test's folders opened to others so that nobody reaches the datasets.
TEST(Hardening, UnreadableOrVanishedDatasetsFolderMakesReadyz503) {
  voxel::test::TempDir dir;
  voxel::test::write_hills_datasets(dir);
  nlohmann::json config = {{"bind", "127.0.0.1"}, {"port", 0}, {"datasets", dir / "datasets"}, {"log_level", "off"}};
  std::ofstream(dir / "serve.json") << config.dump();
  const auto readable = std::filesystem::perms::owner_all | std::filesystem::perms::group_read |
                        std::filesystem::perms::group_exec | std::filesystem::perms::others_read |
                        std::filesystem::perms::others_exec;
  std::vector<std::string> argv;
  if (geteuid() == 0) {
    argv = {"/usr/bin/setpriv", "--reuid=nobody", "--regid=nogroup", "--clear-groups", "--"};
    for (auto& e : std::filesystem::recursive_directory_iterator(dir.path()))
      std::filesystem::permissions(
          e.path(), e.is_directory() ? readable
                                     : std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                           std::filesystem::perms::group_read | std::filesystem::perms::others_read);
    std::filesystem::permissions(dir.path(), readable);
  }
  std::string binary = VOXEL_BINARY;
  if (geteuid() == 0) {  // nobody may not reach the build folder (a checkout under /root): a copy here
    std::filesystem::copy_file(VOXEL_BINARY, dir / "voxel");
    std::filesystem::permissions(dir / "voxel", readable);
    binary = dir / "voxel";
  }
  argv.insert(argv.end(), {binary, "serve", "--config", dir / "serve.json"});
  voxel::test::ChildProcess serve(argv, {}, dir / "serve.err");
  httplib::Client c("127.0.0.1", voxel::test::start_voxel_serve(serve));
  if (geteuid() == 0) {  // the server really is unprivileged
    std::ifstream status("/proc/" + std::to_string(serve.pid()) + "/status");
    std::string line;
    while (std::getline(status, line) && line.rfind("Uid:", 0) != 0) {
    }
    EXPECT_NE(line.find("65534"), std::string::npos) << line;
  }
  ASSERT_EQ(c.Get("/readyz")->status, 200);
  std::filesystem::permissions(dir / "datasets", std::filesystem::perms::none);
  auto r = c.Get("/readyz");
  std::filesystem::permissions(dir / "datasets", readable);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503) << r->body;
  EXPECT_NE(r->body.find("cannot be read"), std::string::npos) << r->body;
  std::filesystem::rename(dir / "datasets", dir / "moved");
  r = c.Get("/readyz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503) << r->body;
  r = c.Get("/v1/datasets");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503) << r->body;
  std::filesystem::rename(dir / "moved", dir / "datasets");
  EXPECT_EQ(c.Get("/readyz")->status, 200);
}

TEST(Hardening, UnreadableFolderIsReadyz503EvenAsRoot) {
  // Vanishing needs no permissions: the check holds for root too.
  Server s;
  httplib::Client c("127.0.0.1", s.port());
  std::filesystem::rename(s.dir / "datasets", s.dir / "gone");
  auto r = c.Get("/readyz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503) << r->body;
  EXPECT_EQ(c.Get(kWideView)->status, 503);
}

TEST(Hardening, SymlinksOutOfTheDatasetsFolderAreRefused) {
  voxel::test::TempDir outside;
  voxel::test::write_generated_dataset(outside / "elsewhere");
  Server s;
  namespace fs = std::filesystem;
  fs::create_directory_symlink(outside / "elsewhere", s.dir / "datasets/linked");
  fs::create_directory_symlink(s.dir / "datasets/hills", s.dir / "datasets/alias");  // inside: fine
  httplib::Client c("127.0.0.1", s.port());
  auto list = c.Get("/v1/datasets");
  ASSERT_TRUE(list);
  EXPECT_EQ(list->body.find("linked"), std::string::npos) << list->body;
  EXPECT_NE(list->body.find("alias"), std::string::npos) << list->body;
  EXPECT_EQ(c.Get("/v1/datasets/linked")->status, 404);
  // A level folder that is a symlink to a folder outside makes the dataset unusable.
  fs::rename(s.dir / "datasets/hills/L1", s.dir / "datasets/hills-L1");
  fs::create_directory_symlink(outside / "elsewhere/L1", s.dir / "datasets/hills/L1");
  std::ofstream(s.dir / "datasets/hills/manifest.json", std::ios::app) << " ";  // reopened on change
  auto r = c.Get("/v1/datasets/hills");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500) << r->body;
  EXPECT_NE(r->body.find("symlink to outside"), std::string::npos) << r->body;
  EXPECT_EQ(r->body.find(s.dir.path()), std::string::npos) << r->body;
  fs::remove(s.dir / "datasets/hills/L1");
  fs::rename(s.dir / "datasets/hills-L1", s.dir / "datasets/hills/L1");
  // Tiles that are symlinks to a file outside (here /etc/passwd) are never followed: opening the
  // dataset lists no level folder (its cost does not grow with its tiles), and the view that
  // needs the tile is refused naming it.
  for (int level : {0, 1})
    for (auto& f : fs::directory_iterator(s.dir / ("datasets/hills/L" + std::to_string(level) + "/color"))) {
      fs::remove(f.path());
      fs::create_symlink("/etc/passwd", f.path());
    }
  fs::remove_all(s.dir / "datasets/hills/.tilestore");  // the view must read the tile's PNGs
  std::ofstream(s.dir / "datasets/hills/manifest.json", std::ios::app) << " ";
  ASSERT_EQ(c.Get("/v1/datasets/hills")->status, 200);
  r = c.Get(kWideView);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500) << r->body;
  EXPECT_NE(r->body.find("file hills/L"), std::string::npos) << r->body;
  EXPECT_NE(r->body.find("symbolic link"), std::string::npos) << r->body;
  EXPECT_EQ(r->body.find("root:"), std::string::npos) << r->body;
  EXPECT_EQ(r->body.find(s.dir.path()), std::string::npos) << r->body;
}

TEST(Hardening, ATileLinkedAwayAfterTheDatasetWasOpenedIsNotFollowed) {
  // The catalog's scan has passed; then every colour tile becomes a link to a valid PNG outside.
  voxel::test::TempDir outside;
  voxel::test::write_generated_dataset(outside / "elsewhere");
  Server s;
  namespace fs = std::filesystem;
  httplib::Client c("127.0.0.1", s.port());
  ASSERT_EQ(c.Get("/v1/datasets/hills")->status, 200);
  for (int level : {0, 1})
    for (auto& f : fs::directory_iterator(s.dir / ("datasets/hills/L" + std::to_string(level) + "/color"))) {
      const fs::path target =
          fs::path(outside / "elsewhere") / ("L" + std::to_string(level)) / "color" / f.path().filename();
      fs::remove(f.path());
      fs::create_symlink(target, f.path());
    }
  auto r = c.Get(kWideView);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500) << r->body;
  EXPECT_NE(r->body.find("file hills/L"), std::string::npos) << r->body;
  EXPECT_NE(r->body.find("symbolic link"), std::string::npos) << r->body;
  EXPECT_EQ(r->body.find(s.dir.path()), std::string::npos) << r->body;
}

TEST(Hardening, ManifestKeyOfTheWrongTypeIsNamedWithItsFile) {
  Server s;
  auto path = s.dir / "datasets/hills/manifest.json";
  auto j = voxel::test::parse_json([&] {
    std::ifstream f(path);
    return std::string(std::istreambuf_iterator<char>(f), {});
  }());
  j["generator"] = 42;
  std::ofstream(path) << j.dump(1);
  httplib::Client c("127.0.0.1", s.port());
  auto r = c.Get("/v1/datasets/hills");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500) << r->body;
  EXPECT_NE(r->body.find("hills/manifest.json"), std::string::npos) << r->body;
  EXPECT_NE(r->body.find("'generator' must be a string"), std::string::npos) << r->body;
  EXPECT_EQ(r->body.find("json.exception"), std::string::npos) << r->body;
}
