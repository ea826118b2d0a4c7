// Issue 29, safe by default: the default config listens on loopback only and allows no CORS
// origin; the start line names every address actually bound. The second address is a dummy (or
// veth) interface's, made in a network namespace of the test's own (a forked child, as root), so the
// machine's network is never touched; 127.0.0.2 would not do (loopback-routed, never a remote peer).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "server_test_support.hpp"

namespace {

constexpr const char* kOtherAddress = "192.0.2.10";  // TEST-NET-1: never routed outside
constexpr int kSkip = 77;

// Whether a TCP connection to host:port is accepted (a local refusal answers at once).
bool connects(const char* host, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, host, &a.sin_addr);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

std::optional<std::string> no_environment(const std::string&) { return std::nullopt; }

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string url(const std::string& host, int port) { return "http://" + host + ":" + std::to_string(port) + "/"; }

// Runs in the forked child, inside its own network namespace. Returns 0, 1 (failure, told in
// `report`) or kSkip (the kernel refused the namespace or the dummy interface).
int check_in_namespace(std::ostream& report, const std::string& datasets) {
  if (::unshare(CLONE_NEWNET) != 0) {
    report << "unshare(CLONE_NEWNET) refused: " << std::strerror(errno);
    return kSkip;
  }
  // A dummy interface, or a veth pair where the kernel has no dummy driver (the namespace is ours:
  // both vanish with it).
  const std::string up = "ip link set lo up && ";
  const std::string address = std::string(" && ip addr add ") + kOtherAddress + "/24 dev vxbind0";
  const std::string dummy = up + "ip link add vxbind0 type dummy" + address + " && ip link set vxbind0 up";
  const std::string veth = up + "ip link add vxbind0 type veth peer name vxbind1" + address +
                           " && ip link set vxbind0 up && ip link set vxbind1 up";
  if (std::system((dummy + " >/dev/null 2>&1").c_str()) != 0 && std::system((veth + " 2>&1").c_str()) != 0) {
    report << "the kernel refused both a dummy interface and a veth pair: " << veth;
    return kSkip;
  }
  int failures = 0;
  auto expect = [&](bool ok, const std::string& what) {
    if (!ok) report << "FAILED: " << what << "\n", ++failures;
  };
  // The built-in defaults and the shipped file: loopback only.
  voxel::ConfigFlags flags;
  flags.port = 0;
  flags.datasets = datasets;
  const std::vector<std::pair<std::string, voxel::ServerConfig>> configs = {
      {"built-in defaults", voxel::load_server_config("", no_environment, flags)},
      {"config/voxel.json",
       voxel::load_server_config(std::string(VOXEL_SOURCE_DIR) + "/config/voxel.json", no_environment, flags)}};
  for (const auto& [name, config] : configs) {
    voxel::test::LiveServer server(config);
    expect(connects("127.0.0.1", server.port()), name + ": reachable on 127.0.0.1");
    expect(!connects(kOtherAddress, server.port()), name + ": unreachable on " + kOtherAddress);
    expect(server.server().urls() == std::vector<std::string>{url("127.0.0.1", server.port())},
           name + ": the start line names 127.0.0.1 only");
  }
  // The control: bound to 0.0.0.0 the same address is reachable, and the start line lists it.
  auto open_config = configs[0].second;
  open_config.bind = "0.0.0.0";
  {
    voxel::test::LiveServer server(open_config);
    expect(connects(kOtherAddress, server.port()), std::string("0.0.0.0: reachable on ") + kOtherAddress);
    const auto urls = server.server().urls();
    expect(!urls.empty() && urls.front() == url("127.0.0.1", server.port()), "0.0.0.0: loopback URL first");
    expect(contains(urls, url(kOtherAddress, server.port())), "0.0.0.0: the dummy address's URL listed");
  }
  // `voxel serve --bind 0.0.0.0` prints one start line per address.
  voxel::test::ChildProcess serve({VOXEL_BINARY, "serve", "--port", "0", "--datasets", datasets, "--bind", "0.0.0.0"});
  std::vector<std::string> lines;
  while (auto line = serve.read_line(std::chrono::seconds(10))) {
    if (line->find("listening on") != std::string::npos) lines.push_back(*line);
    if (line->find(kOtherAddress) != std::string::npos) break;
  }
  serve.signal(SIGTERM);
  serve.wait(std::chrono::seconds(10));
  expect(lines.size() >= 2 && lines[0].find("listening on http://127.0.0.1:") != std::string::npos &&
             lines.back().find(std::string("listening on http://") + kOtherAddress + ":") != std::string::npos,
         "voxel serve --bind 0.0.0.0 prints 127.0.0.1 then " + std::string(kOtherAddress) + " start lines");
  return failures == 0 ? 0 : 1;
}

}  // namespace

TEST(ServerBind, DefaultConfigIsUnreachableOnAnotherAddressAndReachableOnLoopback) {
  voxel::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  const std::string report_path = dir / "report.txt";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    int rc = 1;
    std::ofstream report(report_path);
    try {
      rc = check_in_namespace(report, dir / "datasets");
    } catch (const std::exception& e) {
      report << "exception: " << e.what();
    }
    report.close();
    std::_Exit(rc);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  std::stringstream report;
  report << std::ifstream(report_path).rdbuf();
  ASSERT_TRUE(WIFEXITED(status)) << "the child died: " << report.str();
  if (WEXITSTATUS(status) == kSkip) GTEST_SKIP() << "no network namespace here (needs root): " << report.str();
  EXPECT_EQ(WEXITSTATUS(status), 0) << report.str();
}

TEST(ServerBind, DefaultConfigAllowsNoCrossOrigin) {
  voxel::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  voxel::ServerConfig config;
  config.port = 0;
  config.datasets = dir / "datasets";
  EXPECT_TRUE(config.cors.allowed_origins.empty());
  voxel::test::LiveServer server(config);
  auto c = server.client();
  auto res = c.Get("/v1/datasets", {{"Origin", "https://elsewhere.example"}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_FALSE(res->has_header("Access-Control-Allow-Origin"));
  auto pre =
      c.Options("/v1/render", {{"Origin", "https://elsewhere.example"}, {"Access-Control-Request-Method", "GET"}});
  ASSERT_TRUE(pre);
  EXPECT_FALSE(pre->has_header("Access-Control-Allow-Origin"));
}
