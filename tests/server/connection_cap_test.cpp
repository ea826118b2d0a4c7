// A full connection table and EMFILE (issue 31, item 5). Fails on the front that stopped
// accepting at max_connections (a new client waited in the backlog until an idle connection's
// deadline) and whose poll thread spun on a readable listening socket while accept4 failed with
// EMFILE (1.95 s of CPU every 2 s).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "metrics_probe.hpp"
#include "raw_connection.hpp"
#include "server_test_support.hpp"

namespace {

using namespace std::chrono_literals;
using voxel::test::Raw;

const char* kView = "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=64&height=48&quality=fast";

// CPU seconds (user + system) the process has used, from /proc/PID/stat.
double cpu_seconds(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));  // fields from 3 (state) on
  std::string field;
  long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoll(field);
    if (i == 15) stime = std::stoll(field);
  }
  return double(utime + stime) / double(sysconf(_SC_CLK_TCK));
}

std::string source_address(int i) { return "127.0.0." + std::to_string(1 + i % 20); }

struct ServeChild {
  voxel::test::TempDir dir;
  std::unique_ptr<voxel::test::ChildProcess> process;
  int port = 0;
  // `prefix`: a command the server runs under (prlimit).
  explicit ServeChild(const std::vector<std::string>& prefix = {}) {
    voxel::test::write_hills_datasets(dir);
    nlohmann::json config = {{"bind", "127.0.0.1"},          {"port", 0},
                             {"datasets", dir / "datasets"}, {"log_level", "warn"},
                             {"memory_reserve_mb", 0},       {"timeouts", {{"read_s", 30}, {"keep_alive_s", 30}}}};
    std::ofstream(dir / "serve.json") << config.dump();
    std::vector<std::string> argv = prefix;
    argv.insert(argv.end(), {VOXEL_BINARY, "serve", "--config", dir / "serve.json"});
    process =
        std::make_unique<voxel::test::ChildProcess>(argv, std::map<std::string, std::string>{}, dir / "serve.err");
  }
  std::string log() const {
    std::ifstream f(dir / "serve.err");
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }
};

}  // namespace

// 200 connections from 20 loopback addresses, half idle after a keep-alive request and half
// that never sent a byte, against a cap of 50 (the 2000 scaled to the cap): every new
// client is served, the oldest waiting connections close to make room.
TEST(Hardening, AtTheConnectionCapTheOldestIdleConnectionsMakeRoom) {
  voxel::test::TempDir dir;
  auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
  config.limits.max_connections = 50;
  config.timeouts.read_s = 60;  // no deadline closes an idle connection during the test
  config.timeouts.keep_alive_s = 60;
  voxel::test::LiveServer live(config);
  std::vector<std::unique_ptr<Raw>> idle;
  for (int i = 0; i < 200; ++i) {
    idle.push_back(std::make_unique<Raw>(live.port(), source_address(i).c_str()));
    ASSERT_TRUE(idle.back()->connected()) << i;
    if (i % 2 == 1) continue;  // pre-head: nothing sent
    ASSERT_TRUE(idle.back()->send_text("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n"));
    const std::string reply = idle.back()->read_until(10s, 1);
    ASSERT_EQ(reply.rfind("HTTP/1.1 200", 0), 0u) << "connection " << i << " (cap 50): " << reply;
  }
  // A server that waited at the cap answered none of these until an idle deadline (60 s) passed.
  for (int i = 0; i < 6; ++i) {
    httplib::Client c("127.0.0.1", live.port());
    c.set_read_timeout(10);
    auto res = c.Get("/healthz");
    ASSERT_TRUE(res) << "probe " << i << " unanswered behind 200 idle connections";
    EXPECT_EQ(res->status, 200);
  }
  EXPECT_LE(live.server().open_connections(), 50);
  EXPECT_GE(live.server().evicted_connections(), 150);
  // Oldest first: the first connections were closed, the last ones are still open.
  idle.front()->read_until(2s);
  EXPECT_TRUE(idle.front()->closed_by_server());
  idle.back()->read_until(200ms);
  EXPECT_FALSE(idle.back()->closed_by_server());
}

// RLIMIT_NOFILE lowered to 64 under a running server (its start check saw the usual limit), then
// 200 connections: the cap follows the new limit at the next accept (32), so accept does not use
// the last descriptors. Before, accept4 ran into EMFILE with none left for anything else: in the
// sanitizer build UBSan's vptr check could not open the pipe it probes memory with, reported an
// "invalid vptr" and the server aborted (the render got no answer).
TEST(Hardening, OutOfDescriptorsThePollThreadDoesNotSpin) {
  ServeChild serve;
  serve.port = voxel::test::start_voxel_serve(*serve.process);
  const rlimit low{64, 64};
  ASSERT_EQ(prlimit(serve.process->pid(), RLIMIT_NOFILE, &low, nullptr), 0) << std::strerror(errno);
  {
    std::vector<std::unique_ptr<Raw>> flood;
    for (int i = 0; i < 200; ++i) flood.push_back(std::make_unique<Raw>(serve.port, source_address(i).c_str()));
    std::this_thread::sleep_for(500ms);  // the backlog is accepted (or refused) by now
    const double before = cpu_seconds(serve.process->pid());
    std::this_thread::sleep_for(2s);
    const double used = cpu_seconds(serve.process->pid()) - before;
    // The issue measured 1.95 s of the 2 s (a spinning poll thread); an idle server uses a few
    // clock ticks. "Well under 1 s": the bound leaves room for a loaded machine.
    EXPECT_LT(used, 0.5) << "CPU seconds over 2 s with 200 connections at RLIMIT_NOFILE 64";
    // With the flood still open, a render is answered: the oldest idle connection gives up its
    // descriptor (before, the render waited in the backlog behind EMFILE until read_s = 30 s).
    httplib::Client c("127.0.0.1", serve.port);
    c.set_read_timeout(15);
    auto res = c.Get(kView);
    ASSERT_TRUE(res) << "no render while 200 connections hold RLIMIT_NOFILE 64";
    EXPECT_EQ(res->status, 200) << res->body;
  }
  httplib::Client c("127.0.0.1", serve.port);
  c.set_read_timeout(30);
  auto res = c.Get(kView);
  ASSERT_TRUE(res) << "no render after the flood closed";
  EXPECT_EQ(res->status, 200) << res->body;
  const std::string log = serve.log();
  EXPECT_NE(log.find("RLIMIT_NOFILE is now 64: connection cap 512 -> 32"), std::string::npos) << log;
  EXPECT_EQ(log.find("runtime error"), std::string::npos) << log;
}

// The cap is checked against RLIMIT_NOFILE at start: lowered with a warning naming both figures,
// or refused when no descriptor would be left for connections.
TEST(Hardening, MaxConnectionsIsFittedToRlimitNofileAtStart) {
  {
    ServeChild serve({"/usr/bin/prlimit", "--nofile=64:64", "--"});
    serve.port = voxel::test::start_voxel_serve(*serve.process);
    const std::string log = serve.log();
    EXPECT_NE(log.find("limits.max_connections 512 lowered to 32: RLIMIT_NOFILE is 64"), std::string::npos) << log;
    // At the lowered cap, 200 connections leave the server idle and serving (no EMFILE).
    std::vector<std::unique_ptr<Raw>> flood;
    for (int i = 0; i < 200; ++i) flood.push_back(std::make_unique<Raw>(serve.port, source_address(i).c_str()));
    std::this_thread::sleep_for(500ms);
    const double before = cpu_seconds(serve.process->pid());
    std::this_thread::sleep_for(2s);
    EXPECT_LT(cpu_seconds(serve.process->pid()) - before, 0.5);
    httplib::Client c("127.0.0.1", serve.port);
    c.set_read_timeout(30);
    auto res = c.Get("/healthz");
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200);
  }
  ServeChild serve({"/usr/bin/prlimit", "--nofile=24:24", "--"});
  auto status = serve.process->wait(30s);
  ASSERT_TRUE(status);
  EXPECT_EQ(*status, 2);
  const std::string log = serve.log();
  EXPECT_NE(log.find("limits.max_connections"), std::string::npos) << log;
  EXPECT_NE(log.find("RLIMIT_NOFILE is 24"), std::string::npos) << log;
}
