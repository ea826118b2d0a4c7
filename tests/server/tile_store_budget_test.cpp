// The fast tile stores' disk budget (issue 31: the store filled a disk to 0 bytes free without a
// word in the log): past tile_store_mb no slot is written, one warning says so, renders go on.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <sstream>

#include "server_test_support.hpp"

namespace {

// Bytes the files under `dir` take on disk (the stores are sparse: st_blocks, not st_size).
std::uint64_t disk_bytes(const std::string& dir) {
  std::uint64_t total = 0;
  for (auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    struct stat st {};
    if (e.is_regular_file() && ::stat(e.path().c_str(), &st) == 0) total += std::uint64_t(st.st_blocks) * 512;
  }
  return total;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST(Hardening, TheTileStoreStopsAtItsDiskBudget) {
  voxel::test::TempDir dir;
  std::filesystem::create_directories(dir / "datasets");
  // 10 x 10 level-0 tiles of 128^2 (80 KiB a stored slot): ~8 MiB of store, over a 1 MiB budget.
  voxel::test::GeneratedDataset spec;
  spec.width = spec.height = 1280;
  voxel::test::write_generated_dataset(dir / "datasets/big", spec);
  auto config = voxel::test::test_config(dir / "datasets");
  config.tile_store_mb = 1;
  config.log_level = "warn";
  std::ostringstream log;
  {
    voxel::test::LiveServer live(config, &log);
    auto c = live.client();
    for (const char* at : {"x=640&y=640", "x=200&y=200", "x=1100&y=300", "x=300&y=1100", "x=1100&y=1100"}) {
      auto res = c.Get(std::string("/v1/render?dataset=big&") + at +
                       "&alt=900&pitch=-60&width=160&height=120&distance=2000&quality=fast");
      ASSERT_TRUE(res);
      EXPECT_EQ(res->status, 200) << at << ": " << res->body;  // renders answer with the store full
    }
  }
  const std::string store = dir / "datasets/big/.tilestore";
  ASSERT_TRUE(std::filesystem::exists(store)) << "no store was written";
  // The budget counts the level files' headers and records too; slots are reserved before they
  // are written, so the bound holds with render threads writing at once.
  EXPECT_LE(disk_bytes(store), std::uint64_t(1) << 20) << "store over tile_store_mb = 1";
  EXPECT_EQ(count(log.str(), "tile store full"), 1) << log.str();
  EXPECT_NE(log.str().find("tile_store_mb = 1 "), std::string::npos) << log.str();
}
