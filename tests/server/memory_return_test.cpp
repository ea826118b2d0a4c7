// Issue 31, "memory returns after load": a burst of 4K renders from 16 concurrent clients raises
// the server's RSS, and a few seconds of idle bring it back near its level before the burst (the
// frame-sized buffers are mapped and unmapped, the rest trimmed when the server goes idle).
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "http_fixture.hpp"
#include "metrics_probe.hpp"

namespace {

using namespace std::chrono_literals;

// The server runs in this process (LiveServer), so its RSS is this process's.
using voxel::test::rss_kib;
std::string view_4k(int client) {
  return "/v1/render?dataset=hills&x=" + std::to_string(120 + 4 * client) +
         "&y=190&alt=150&heading=0&pitch=-20&width=3840&height=2160&quality=fast";
}

}  // namespace

TEST(Memory, RssReturnsNearItsLevelAfterABurstOf4kRenders) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the figure is glibc's allocator's: ASan's allocator and quarantine keep freed memory by design";
#endif
  voxel::test::TempDir dir;
  auto config = voxel::test::test_config(voxel::test::write_hills_datasets(dir));
  constexpr int kClients = 16;
  config.threads = kClients + 4;
  config.limits.max_width = 3840;
  config.limits.max_height = 2160;
  config.limits.max_pixels = 3840 * 2160;
  config.limits.max_concurrent_renders = kClients;
  config.limits.max_queued_renders = kClients;
  config.limits.queue_wait_ms = 60000;
  // All 16 admitted at once (a 4K fast view costs 8.3): the burst the issue measured.
  config.lanes.interactive = {kClients * 9.0, kClients, 60000, 60000, 1};
  voxel::test::LiveServer live(config);
  auto warm = live.client().Get(
      "/v1/render?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&width=1280&height=720&quality=fast");
  ASSERT_TRUE(warm && warm->status == 200);
  const long before = rss_kib();

  std::atomic<long> peak{before};
  std::atomic<bool> done{false};
  std::thread sampler([&] {
    while (!done) {
      peak = std::max(peak.load(), rss_kib());
      std::this_thread::sleep_for(20ms);
    }
  });
  std::atomic<int> ok{0};
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k)
    clients.emplace_back([&, k] {
      auto c = live.client();
      c.set_read_timeout(voxel::test::kEventTimeout);
      auto r = c.Get(view_4k(k));
      if (r && r->status == 200) ++ok;
    });
  for (auto& t : clients) t.join();
  done = true;
  sampler.join();
  EXPECT_EQ(ok, kClients);

  // Idle: the server trims once nothing has run for its idle delay; the figure is read until it
  // is back within the margin or 10 s have passed (a bound on the wait, not on the server).
  // Margin from measurements (docs/hardening.md): +520-620 MiB at the peak, +32-90 MiB left after
  // idle (the tile cache, the arenas' small blocks); before, the whole peak (+730 MiB) stayed.
  constexpr long kMarginMiB = 128;
  long after = rss_kib();
  voxel::test::wait_until(
      [&] {
        after = rss_kib();
        return after - before < kMarginMiB * 1024;
      },
      10s);
  std::cout << "RSS before " << before / 1024 << " MiB, peak " << peak / 1024 << " MiB, after idle " << after / 1024
            << " MiB\n";
  // The burst must rise well past the margin for the return to mean something; how far depends on
  // how many of the 16 renders overlap (+480-510 MiB beside other tests under ctest -j2).
  EXPECT_GT(peak - before, 2 * kMarginMiB * 1024) << "the burst did not raise the RSS: it measured nothing";
  EXPECT_LT(after - before, kMarginMiB * 1024)
      << "before " << before / 1024 << " MiB, peak " << peak / 1024 << " MiB, after idle " << after / 1024 << " MiB";
}
