// Symlinks inside a dataset are never followed (issue 11): a tile, a level folder or the manifest
// that is a link is an error naming the file, even when the link leads to a valid PNG (so the
// refusal is not just a decoding failure); a tile store file that is a link is replaced, never
// read or written through. The dataset folder itself may be a link.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "generated_dataset.hpp"
#include "temp_dir.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/tile_store.hpp"

using namespace voxel;
namespace fs = std::filesystem;

namespace {

// What the Error a tile read throws says ("file: why"), or "" if none.
std::string tile_error(const std::string& ds, int level, int tx, int ty) {
  try {
    open_dataset(ds, std::make_shared<TileCache>(1 << 20))->tile(level, tx, ty);
  } catch (const Error& e) {
    return e.what();  // "subject: message"
  }
  return "";
}

std::string bytes_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

class DatasetLinks : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("VOXEL_TILE_STORE", "off", 1);  // tiles come from their PNGs (the store has its own test)
    test::write_generated_dataset(dir / "ds");
    test::write_generated_dataset(dir / "other");  // a valid dataset outside "ds" to link into
    ds = dir / "ds";
  }
  void TearDown() override { unsetenv("VOXEL_TILE_STORE"); }
  test::TempDir dir;
  std::string ds;
};

}  // namespace

TEST_F(DatasetLinks, ATileLinkedToAValidPngElsewhereIsRefusedNamingTheTile) {
  ASSERT_EQ(tile_error(ds, 0, 1, 0), "");
  const std::string tile = tile_path(ds, 0, 1, 0, true);
  fs::remove(tile);
  fs::create_symlink(tile_path(dir / "other", 0, 1, 0, true), tile);
  const std::string e = tile_error(ds, 0, 1, 0);
  EXPECT_EQ(e.rfind(tile + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("symbolic link"), std::string::npos) << e;
  // And the case: a link to /etc/passwd (a height tile this time).
  const std::string height = tile_path(ds, 1, 0, 0, false);
  fs::remove(height);
  fs::create_symlink("/etc/passwd", height);
  const std::string e2 = tile_error(ds, 1, 0, 0);
  EXPECT_EQ(e2.rfind(height + ": ", 0), 0u) << e2;
  EXPECT_NE(e2.find("symbolic link"), std::string::npos) << e2;
  EXPECT_EQ(e2.find("root:"), std::string::npos) << e2;
}

TEST_F(DatasetLinks, ALinkedLevelFolderIsRefusedNamingIt) {
  fs::remove_all(fs::path(ds) / "L0/height");
  fs::create_directory_symlink(fs::path(dir / "other") / "L0/height", fs::path(ds) / "L0/height");
  const std::string e = tile_error(ds, 0, 0, 0);
  EXPECT_EQ(e.rfind(tile_path(ds, 0, 0, 0, false) + ": L0/height is a symbolic link", 0), 0u) << e;
}

TEST_F(DatasetLinks, ALinkedManifestIsRefused) {
  fs::remove(fs::path(ds) / "manifest.json");
  fs::create_symlink(fs::path(dir / "other") / "manifest.json", fs::path(ds) / "manifest.json");
  try {
    open_dataset(ds, nullptr);
    FAIL() << "a linked manifest was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), (fs::path(ds) / "manifest.json").string());
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
  }
}

TEST_F(DatasetLinks, AFifoOrAFolderAsATileIsNotAFileAndDoesNotBlock) {
  const std::string fifo = tile_path(ds, 0, 2, 1, true), folder = tile_path(ds, 0, 0, 1, true);
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_NE(tile_error(ds, 0, 2, 1).find("is not a regular file"), std::string::npos);
  fs::remove(folder);
  fs::create_directory(folder);
  EXPECT_NE(tile_error(ds, 0, 0, 1).find("is not a regular file"), std::string::npos);
}

TEST_F(DatasetLinks, TheDatasetFolderItselfMayBeALink) {
  fs::create_directory_symlink(ds, dir / "alias");
  EXPECT_EQ(tile_error(dir / "alias", 0, 1, 1), "");
}

TEST_F(DatasetLinks, ALinkedTileStoreFileIsReplacedNotReadOrWrittenThrough) {
  unsetenv("VOXEL_TILE_STORE");
  const fs::path store = fs::path(TileStore::folder_for(ds)) / "L0.tiles";
  ASSERT_FALSE(store.parent_path().empty()) << "no writable tile store folder";
  {
    auto t = open_dataset(ds, std::make_shared<TileCache>(1));
    for (int ty = 0; ty < t->info().tiles_y(0); ++ty)
      for (int tx = 0; tx < t->info().tiles_x(0); ++tx) t->tile(0, tx, ty);  // fills L0.tiles
  }
  ASSERT_TRUE(fs::is_regular_file(store));
  // The filled store moved outside and linked back: valid, so following the link would read it.
  const fs::path outside = dir / "elsewhere.tiles";
  fs::rename(store, outside);
  fs::create_symlink(outside, store);
  const std::string before = bytes_of(outside);
  auto t = open_dataset(ds, std::make_shared<TileCache>(1));
  auto tile = t->tile(0, 1, 0);
  const auto stats = tile_store_stats(*t);
  EXPECT_EQ(stats.hits, 0u) << "the store was read through the link";
  EXPECT_GE(stats.rebuilds, 1u);
  EXPECT_FALSE(fs::is_symlink(store));
  EXPECT_TRUE(fs::is_regular_file(store));
  EXPECT_EQ(bytes_of(outside), before) << "the link's target was written";
  EXPECT_EQ(tile->w, 128);
}
