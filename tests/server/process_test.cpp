// `voxel serve` as a process: the same pixels as `voxel render` with the same flags, SIGTERM
// drains in-flight requests and exits 0, config errors name the key, env overrides apply.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <future>
#include <sstream>

#include "http_fixture.hpp"
#include "voxel/render/png.hpp"

using voxel::test::ChildProcess;
using voxel::test::TempDir;

namespace {

struct View {
  std::string name;
  std::map<std::string, std::string> params;  // the same names as query parameters and flags
};

// Runs `voxel render` with --<key> <value> for every parameter; returns the PNG path.
std::string voxel_render(const TempDir& dir, const std::string& source_flag, const std::string& source,
                         const View& view, bool depth) {
  std::vector<std::string> argv = {VOXEL_BINARY, "render", source_flag, source};
  for (auto& [k, v] : view.params) {
    argv.push_back("--" + k);
    argv.push_back(v);
  }
  std::string out = dir / (view.name + ".png");
  argv.push_back("--out");
  argv.push_back(out);
  if (depth) {
    argv.push_back("--depth-out");
    argv.push_back(dir / (view.name + "_depth.png"));
  }
  ChildProcess p(argv, {}, dir / "render.err");
  auto status = p.wait(std::chrono::seconds(60));
  EXPECT_EQ(status, 0) << "voxel render failed for " << view.name;
  return out;
}

std::string query_of(const std::string& dataset, const View& view) {
  std::string q = "/v1/render?dataset=" + dataset;
  for (auto& [k, v] : view.params) q += "&" + k + "=" + v;
  return q;
}

const std::vector<View> kViews = {
    {"plain", {{"x", "150"}, {"y", "190"}, {"alt", "150"}}},
    {"turned",
     {{"x", "40.25"},
      {"y", "60.5"},
      {"alt", "130"},
      {"heading", "123.4"},
      {"pitch", "-25"},
      {"fov", "70"},
      {"width", "200"},
      {"height", "120"},
      {"distance", "400"},
      {"quality", "fast"}}},
    {"effects",
     {{"x", "290"},
      {"y", "10"},
      {"alt", "200"},
      {"heading", "225"},
      {"pitch", "5"},
      {"quality", "high"},
      {"sky", "336699"},
      {"fog", "150"},
      {"width", "160"},
      {"height", "100"}}},
    {"reference",
     {{"x", "150"},
      {"y", "100"},
      {"alt", "140"},
      {"heading", "90"},
      {"pitch", "-30"},
      {"quality", "reference"},
      {"width", "64"},
      {"height", "48"},
      {"distance", "300"}}},
};

void write_config(const std::string& path, const nlohmann::json& j) { std::ofstream(path) << j.dump(2); }

}  // namespace

TEST(ServeProcess, RendersTheSamePixelsAsVoxelRender) {
  TempDir dir;
  voxel::test::write_hills_datasets(dir);
  write_config(dir / "serve.json",
               {{"bind", "127.0.0.1"}, {"port", 0}, {"datasets", dir / "datasets"}, {"log_level", "off"}});
  ChildProcess serve({VOXEL_BINARY, "serve", "--config", dir / "serve.json"}, {}, dir / "serve.err");
  int port = voxel::test::start_voxel_serve(serve);
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(60);
  for (const auto& view : kViews) {
    SCOPED_TRACE(view.name);
    auto res = c.Get(query_of("hills", view).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    auto served = voxel::test::decode_png_rgb(res->body);
    auto cli = voxel::read_png_rgb(voxel_render(dir, "--dataset", dir / "datasets/hills", view, true));
    ASSERT_EQ(served.width, cli.width);
    ASSERT_EQ(served.height, cli.height);
    EXPECT_TRUE(served.rgb == cli.rgb) << "server and voxel render differ";
    auto depth = c.Get((query_of("hills", view) + "&format=depth").c_str());
    ASSERT_TRUE(depth);
    EXPECT_TRUE(voxel::test::decode_png_grey(depth->body).value ==
                voxel::read_png_grey(dir / (view.name + "_depth.png")).value)
        << "depth differs";
  }
}

TEST(ServeProcess, MapPairFromTheConfigRendersAsVoxelRenderMap) {
  const std::string color = std::string(VOXEL_SHARED_DATA) + "/comanche/C1W.png";
  const std::string height = std::string(VOXEL_SHARED_DATA) + "/comanche/D1.png";
  if (!std::filesystem::exists(color) || !std::filesystem::exists(height))
    GTEST_SKIP() << "needs the Comanche maps in " << VOXEL_SHARED_DATA << "/comanche (not shipped with the project)";
  TempDir dir;
  write_config(dir / "serve.json", {{"bind", "127.0.0.1"},
                                    {"port", 0},
                                    {"datasets", ""},
                                    {"log_level", "off"},
                                    {"maps", {{{"name", "comanche1"}, {"color", color}, {"height", height}}}}});
  ChildProcess serve({VOXEL_BINARY, "serve", "--config", dir / "serve.json"}, {}, dir / "serve.err");
  int port = voxel::test::start_voxel_serve(serve);
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(60);
  // Past the map edge on purpose: the pair is periodic.
  View view{"comanche",
            {{"x", "1500"},
             {"y", "-300"},
             {"alt", "180"},
             {"heading", "45"},
             {"pitch", "-15"},
             {"quality", "balanced"},
             {"width", "320"},
             {"height", "200"},
             {"distance", "800"}}};
  auto res = c.Get(query_of("comanche1", view).c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  auto cli = voxel::read_png_rgb(voxel_render(dir, "--map", color + ":" + height, view, false));
  EXPECT_TRUE(voxel::test::decode_png_rgb(res->body).rgb == cli.rgb);
}

TEST(ServeProcess, SigtermDrainsInFlightRequestsAndExitsZero) {
  TempDir dir;
  voxel::test::write_hills_datasets(dir);
  // Neither the heavy lane's deadline nor the drain's limit (10 s each) is what this tests: under
  // the sanitizers on a busy 2-core machine the reference render below took longer (504).
  write_config(dir / "serve.json", {{"bind", "127.0.0.1"},
                                    {"port", 0},
                                    {"datasets", dir / "datasets"},
                                    {"render_threads", 1},
                                    {"lanes", {{"heavy", {{"deadline_ms", 120000}}}}},
                                    {"timeouts", {{"drain_s", 60}}}});
  ChildProcess serve({VOXEL_BINARY, "serve", "--config", dir / "serve.json"}, {}, dir / "serve.err");
  int port = voxel::test::start_voxel_serve(serve);
  // A slow render: reference quality, single-threaded.
  auto slow = std::async(std::launch::async, [port] {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(60);
    auto r = c.Get("/v1/render?dataset=hills&x=150&y=190&alt=150&pitch=-20&width=400&height=300&quality=reference");
    return r ? r->status : -1;
  });
  // Wait until it is rendering, then ask the server to stop.
  httplib::Client probe("127.0.0.1", port);
  bool in_flight = false;
  for (int i = 0; i < 200 && !in_flight; ++i) {
    auto m = probe.Get("/metrics");
    in_flight = m && m->body.find("\nvoxel_renders_in_flight 1\n") != std::string::npos;
    if (!in_flight) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(in_flight) << "the slow render never started (or finished too fast to be caught)";
  serve.signal(SIGTERM);
  EXPECT_EQ(slow.get(), 200) << "the in-flight request was dropped";
  EXPECT_EQ(serve.wait(std::chrono::seconds(20)), 0);
  // Stopped for good: no one listens any more.
  httplib::Client after("127.0.0.1", port);
  after.set_connection_timeout(1);
  EXPECT_FALSE(after.Get("/healthz"));
  std::ifstream err(dir / "serve.err");
  std::string log((std::istreambuf_iterator<char>(err)), {});
  EXPECT_NE(log.find("draining"), std::string::npos) << log;
  // Every log line (the drain's included) is one JSON object with ts and instance (issue 29).
  std::istringstream lines(log);
  int parsed = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_TRUE(j.is_object()) << line;
    EXPECT_TRUE(j.contains("ts") && j.contains("instance")) << line;
    ++parsed;
  }
  EXPECT_GE(parsed, 2) << log;
}

TEST(ServeProcess, ConfigErrorsNameTheKeyAndExitNonZero) {
  TempDir dir;
  write_config(dir / "bad.json", {{"limits", {{"max_width", -3}}}});
  struct Case {
    std::vector<std::string> args;
    std::map<std::string, std::string> env;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {{"--config", dir / "bad.json"}, {}, "limits.max_width"},
      {{"--config", dir / "missing.json"}, {}, "missing.json"},
      {{"--port", "99999", "--datasets", dir.path()}, {}, "--port"},
      {{"--datasets", dir / "nowhere"}, {}, "datasets"},
      {{"--datasets", dir.path()}, {{"VOXEL_THREADS", "lots"}}, "VOXEL_THREADS"},
  };
  for (const auto& k : cases) {
    std::vector<std::string> argv = {VOXEL_BINARY, "serve", "--bind", "127.0.0.1"};
    argv.insert(argv.end(), k.args.begin(), k.args.end());
    std::filesystem::remove(dir / "err.txt");
    ChildProcess p(argv, k.env, dir / "err.txt");
    auto status = p.wait(std::chrono::seconds(20));
    ASSERT_TRUE(status.has_value()) << k.expected << ": still running";
    EXPECT_NE(*status, 0) << k.expected;
    std::ifstream err(dir / "err.txt");
    std::string text((std::istreambuf_iterator<char>(err)), {});
    EXPECT_NE(text.find(k.expected), std::string::npos) << text;
  }
}

TEST(ServeProcess, EnvironmentAndFlagsOverrideTheFile) {
  TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  write_config(dir / "serve.json",
               {{"bind", "127.0.0.1"}, {"port", 1}, {"datasets", "/nonexistent"}, {"instance", "file"}});
  // --port and --datasets beat the file; VOXEL_INSTANCE beats the file's instance.
  ChildProcess serve(
      {VOXEL_BINARY, "serve", "--config", dir / "serve.json", "--port", "0", "--datasets", dir / "datasets"},
      {{"VOXEL_INSTANCE", "from-env"}}, dir / "serve.err");
  int port = voxel::test::start_voxel_serve(serve);
  httplib::Client c("127.0.0.1", port);
  auto res = c.Get("/healthz");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->get_header_value("X-Voxel-Instance"), "from-env");
  serve.signal(SIGTERM);
  EXPECT_EQ(serve.wait(std::chrono::seconds(20)), 0);
}
