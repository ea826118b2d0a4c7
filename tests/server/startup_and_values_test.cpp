// Lesser findings of issue 31, each against a real server: a number's text with two signs or a
// NUL (the shared parser, renderer/src/params.cpp), the default instance name's port, and a
// memory reserve over the memory available.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "server_test_support.hpp"
#include "voxel/render/params.hpp"

namespace {

using namespace std::chrono_literals;

const std::string kView = "/v1/render?dataset=hills&y=190&alt=150&pitch=-20&width=32&height=24";

struct HillsServer {
  voxel::test::TempDir dir;
  std::unique_ptr<voxel::test::LiveServer> live;
  explicit HillsServer(const std::string& instance = "test") {
    auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
    config.instance = instance;
    live = std::make_unique<voxel::test::LiveServer>(config);
  }
};

// The status and the error's param of GET target.
std::pair<int, std::string> refusal(const voxel::test::LiveServer& live, const std::string& target) {
  auto res = live.client().Get(target);
  if (!res) return {0, ""};
  auto j = voxel::test::parse_json(res->body);
  std::string param =
      j.is_object() && j.contains("error") && j["error"]["param"].is_string() ? j["error"]["param"] : "";
  return {res->status, param};
}

}  // namespace

TEST(Hardening, NumberTextTakesOneSignAndNothingAroundIt) {
  std::string error;
  for (const char* bad : {"+-5", "-+5", "++5", "--5", "+", "-", "", " 5", "5 ", "0x10"})
    EXPECT_FALSE(voxel::number_from_text(bad, error)) << bad;
  EXPECT_FALSE(voxel::number_from_text(std::string("5\0", 2), error));
  EXPECT_EQ(error, "is not a number");
  EXPECT_FALSE(voxel::number_from_text("1e999", error));
  EXPECT_EQ(error, "is not a finite number");
  EXPECT_EQ(voxel::number_from_text("+5", error), 5);
  EXPECT_EQ(voxel::number_from_text("-5", error), -5);
  EXPECT_EQ(voxel::number_from_text("2.5e1", error), 25);
}

// Before: x=+-5 (the '+' as %2B: a bare one is a space) rendered at x = -5; the NUL cases held
// already on ffda950 and stay tested here.
TEST(Hardening, TwoSignsOrANulInAValueAre400NamingIt) {
  HillsServer s;
  EXPECT_EQ(refusal(*s.live, kView + "&x=%2B-5"), std::make_pair(400, std::string("x")));
  EXPECT_EQ(refusal(*s.live, kView + "&x=+-5"), std::make_pair(400, std::string("x")));
  EXPECT_EQ(refusal(*s.live, kView + "&x=-%2B5"), std::make_pair(400, std::string("x")));
  EXPECT_EQ(refusal(*s.live, kView + "&x=150&quality=5%00"), std::make_pair(400, std::string("quality")));
  EXPECT_EQ(refusal(*s.live, kView + "&x=150&quality=fast%00"), std::make_pair(400, std::string("quality")));
  EXPECT_EQ(refusal(*s.live, kView + "&x=150&format=jpeg&jpeg_quality=5%00"),
            std::make_pair(400, std::string("jpeg_quality")));
  EXPECT_EQ(refusal(*s.live, kView + "&x=%2B150").first, 200);  // one '+' (as %2B) is still a sign
}

// Before: "host:0" with port 0 in the config.
TEST(Hardening, TheDefaultInstanceNameHasThePortBound) {
  HillsServer s("");
  auto res = s.live->client().Get("/healthz");
  ASSERT_TRUE(res);
  const std::string suffix = ":" + std::to_string(s.live->port());
  const std::string instance = voxel::test::parse_json(res->body)["instance"];
  ASSERT_GE(instance.size(), suffix.size());
  EXPECT_EQ(instance.substr(instance.size() - suffix.size()), suffix) << instance;
  EXPECT_EQ(res->get_header_value("X-Voxel-Instance"), instance);
  EXPECT_EQ(s.live->server().instance(), instance);
}

// Before: `voxel serve` exited with a bare "std::bad_alloc".
TEST(Hardening, AMemoryReserveOverWhatIsAvailableIsAConfigError) {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  long long kib = 0;
  while (meminfo >> key >> kib && key != "MemAvailable:") meminfo.ignore(256, '\n');
  ASSERT_EQ(key, "MemAvailable:");
  if ((kib >> 10) > 60000) GTEST_SKIP() << "more than the config's largest memory_reserve_mb is available";
  voxel::test::TempDir dir;
  nlohmann::json config = {{"bind", "127.0.0.1"}, {"port", 0}, {"datasets", ""}, {"memory_reserve_mb", 65536}};
  std::ofstream(dir / "serve.json") << config.dump();
  voxel::test::ChildProcess serve({VOXEL_BINARY, "serve", "--config", dir / "serve.json"}, {}, dir / "serve.err");
  auto status = serve.wait(30s);
  ASSERT_TRUE(status);
  EXPECT_EQ(*status, 2);
  std::ifstream f(dir / "serve.err");
  const std::string err((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(err.find("memory_reserve_mb: 65536 MiB is more than the memory available ("), std::string::npos) << err;
  EXPECT_EQ(err.find("bad_alloc"), std::string::npos) << err;
}
