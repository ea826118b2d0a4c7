// Two `voxel serve` replicas behind Debian's nginx running the project's docker/nginx.conf
// (upstreams rewritten to 127.0.0.1, a temporary prefix): requests spread over both, and killing
// one replica mid-traffic loses no request. Loopback only, bounded loops.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <future>
#include <regex>
#include <sstream>

#include "http_fixture.hpp"
#include "support/nginx.hpp"

using voxel::test::ChildProcess;
using voxel::test::free_loopback_port;
using voxel::test::kNginx;
using voxel::test::NginxProcess;
using voxel::test::TempDir;

namespace {

// docker/nginx.conf with its upstream servers and listen port replaced, and every path nginx
// writes moved into `prefix`.
std::string test_nginx_conf(const std::string& prefix, int listen_port, const std::vector<int>& replicas) {
  std::ifstream in(std::string(VOXEL_SOURCE_DIR) + "/docker/nginx.conf");
  std::stringstream text;
  text << in.rdbuf();
  std::string conf = text.str();
  std::string servers;
  for (int p : replicas) servers += "    server 127.0.0.1:" + std::to_string(p) + " max_fails=1 fail_timeout=5s;\n";
  const std::regex upstream_line(R"( *server voxel-\d+:8080[^;]*;\n)");
  conf = std::regex_replace(conf, upstream_line, "", std::regex_constants::format_first_only);
  conf = std::regex_replace(conf, upstream_line, "");
  conf = std::regex_replace(conf, std::regex(R"((upstream voxel \{\n))"), "$1" + servers);
  conf =
      std::regex_replace(conf, std::regex(R"(listen 8080;)"), "listen 127.0.0.1:" + std::to_string(listen_port) + ";");
  conf = std::regex_replace(conf, std::regex(R"(access_log /dev/stdout)"), "access_log " + prefix + "/access.log");
  conf = std::regex_replace(conf, std::regex(R"(error_log /dev/stderr)"), "error_log " + prefix + "/error.log");
  conf = std::regex_replace(conf, std::regex(R"(worker_processes auto;)"),
                            "worker_processes 1;\npid " + prefix + "/nginx.pid;\nerror_log " + prefix + "/error.log;");
  conf = std::regex_replace(conf, std::regex(R"(http \{\n)"), "http {\n" + voxel::test::nginx_temp_paths(prefix));
  return conf;
}

std::string render_path(int i) {
  return "/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=64&height=48&quality=fast&heading=" +
         std::to_string(i % 360);
}

}  // namespace

class Replicas : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(access(kNginx, X_OK), 0) << "needs Debian's nginx (nginx-light, scripts/deps.sh) at " << kNginx;
    voxel::test::write_hills_datasets(dir_);
    for (const char* name : {"replica-a", "replica-b"}) {
      replicas_.push_back(std::make_unique<ChildProcess>(
          std::vector<std::string>{VOXEL_BINARY, "serve", "--bind", "127.0.0.1", "--port", "0", "--datasets",
                                   dir_ / "datasets"},
          std::map<std::string, std::string>{{"VOXEL_INSTANCE", name}, {"VOXEL_LOG_LEVEL", "warn"}},
          dir_ / (std::string(name) + ".err")));
      ports_.push_back(voxel::test::start_voxel_serve(*replicas_.back()));
    }
    chmod(dir_.path().c_str(), 0755);  // nginx workers run as an unprivileged user
    nginx_port_ = free_loopback_port();
    std::ofstream(dir_ / "nginx.conf") << test_nginx_conf(dir_.path(), nginx_port_, ports_);
    nginx_ = std::make_unique<NginxProcess>(dir_.path(), dir_ / "nginx.conf");
    ASSERT_TRUE(voxel::test::wait_for_http(nginx_port_, "/healthz", std::chrono::seconds(10)))
        << "nginx did not come up; see " << dir_ / "error.log";
  }
  void TearDown() override {
    if (nginx_) nginx_->stop();  // graceful (SIGQUIT), bounded
  }

  TempDir dir_;
  std::vector<std::unique_ptr<ChildProcess>> replicas_;
  std::vector<int> ports_;
  std::unique_ptr<NginxProcess> nginx_;
  int nginx_port_ = 0;
};

TEST_F(Replicas, RequestsSpreadOverBothReplicas) {
  httplib::Client c("127.0.0.1", nginx_port_);
  std::map<std::string, int> served;
  for (int i = 0; i < 20; ++i) {
    auto r = c.Get(render_path(i).c_str());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    ++served[r->get_header_value("X-Voxel-Instance")];
  }
  EXPECT_EQ(served.size(), 2u);
  EXPECT_GE(served["replica-a"], 5);
  EXPECT_GE(served["replica-b"], 5);
  // Stateless: both replicas give the same bytes (and the same ETag) for the same request.
  auto a = httplib::Client("127.0.0.1", ports_[0]).Get(render_path(7).c_str());
  auto b = httplib::Client("127.0.0.1", ports_[1]).Get(render_path(7).c_str());
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->get_header_value("ETag"), b->get_header_value("ETag"));
  EXPECT_EQ(a->body, b->body);
}

TEST_F(Replicas, KillingOneReplicaLosesNoRequest) {
  constexpr int kClients = 3, kPerClient = 40;
  std::atomic<int> done{0}, client_retries{0};
  std::vector<std::future<std::vector<int>>> clients;
  for (int k = 0; k < kClients; ++k)
    clients.push_back(std::async(std::launch::async, [&, k] {
      httplib::Client c("127.0.0.1", nginx_port_);
      c.set_read_timeout(30);
      std::vector<int> statuses;
      for (int i = 0; i < kPerClient; ++i) {
        auto r = c.Get(render_path(k * 1000 + i).c_str());
        // nginx retries on B every request A had not started answering. A response A was in the
        // middle of sending when it died cannot be retried by nginx (its header has gone out):
        // the client sees a transport error and, the GET being idempotent, asks again. That can
        // happen at most once per connection, at the moment of the kill.
        if (!r) {
          ++client_retries;
          r = c.Get(render_path(k * 1000 + i).c_str());
        }
        statuses.push_back(r ? r->status : -1);
        ++done;
      }
      return statuses;
    }));
  // Kill replica A hard (no drain) once traffic is flowing.
  for (int i = 0; i < 500 && done < kClients * kPerClient / 4; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  replicas_[0]->signal(SIGKILL);
  ASSERT_TRUE(replicas_[0]->wait(std::chrono::seconds(5)).has_value());
  int ok = 0, total = 0;
  for (auto& f : clients)
    for (int status : f.get()) {
      ++total;
      ok += status == 200;
      EXPECT_EQ(status, 200);
    }
  EXPECT_EQ(ok, total);
  EXPECT_EQ(total, kClients * kPerClient);
  EXPECT_LE(client_retries.load(), kClients) << "more cut responses than connections in flight at the kill";
  // The kill happened mid-traffic: A had answered some requests, and nginx had to retry at least
  // one on B (its access log lists both upstreams for a retried request).
  std::ifstream log(dir_ / "access.log");
  std::string line;
  int by_a = 0, retried = 0;
  const std::string a = "127.0.0.1:" + std::to_string(ports_[0]);
  while (std::getline(log, line)) {
    if (line.find("upstream=" + a + " ") != std::string::npos) ++by_a;
    if (line.find(a + ", ") != std::string::npos) ++retried;
  }
  EXPECT_GT(by_a, 0);
  EXPECT_GE(retried, 1);
  // Everything after the kill went to B.
  httplib::Client c("127.0.0.1", nginx_port_);
  for (int i = 0; i < 4; ++i) {
    auto r = c.Get(render_path(5000 + i).c_str());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->get_header_value("X-Voxel-Instance"), "replica-b");
  }
}
