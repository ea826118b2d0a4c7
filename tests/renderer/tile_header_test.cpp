// A tile's PNG header against the manifest (issue 31, item 6): a tile whose IHDR says a size or
// depth other than the manifest's is refused from its header, before any pixel is decoded, and
// the failure is remembered until one of its files changes (device, inode, size or mtime). Fails
// on the reader that decoded the whole PNG first (an 8000x8000 tile with a truncated IDAT then
// failed as "truncated", after allocating 128 MB) and decoded it again on every request.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <cstdint>
#include <fstream>

#include "generated_dataset.hpp"
#include "temp_dir.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/dataset.hpp"

using namespace voxel;

namespace {

std::uint32_t crc32_of(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string be32(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 255), char((v >> 8) & 255), char(v & 255)};
}

std::string chunk(const std::string& type, const std::string& data) {
  return be32(std::uint32_t(data.size())) + type + data + be32(crc32_of(type + data));
}

// A 16-bit grey PNG whose header says width x height, with a truncated IDAT (no pixels follow).
std::string truncated_png(std::uint32_t width, std::uint32_t height, int bit_depth = 16) {
  const std::string ihdr = be32(width) + be32(height) + std::string{char(bit_depth), 0, 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", std::string("\x78\x01", 2)) +
         chunk("IEND", "");
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);  // in place: the inode stays
  f << bytes;
}

// What the Error of a tile read says ("file: why"), or "" when the tile loads.
std::string tile_error(const Terrain& terrain, int level, int tx, int ty) {
  try {
    terrain.tile(level, tx, ty);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

class TileHeader : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("VOXEL_TILE_STORE", "off", 1);  // tiles come from their PNGs
    test::write_generated_dataset(dir / "ds");
    ds = dir / "ds";
  }
  void TearDown() override { unsetenv("VOXEL_TILE_STORE"); }
  test::TempDir dir;
  std::string ds;
};

}  // namespace

TEST_F(TileHeader, AnOversizedTileIsRefusedFromItsHeaderBeforeDecoding) {
  const std::string tile = tile_path(ds, 0, 0, 0, false);
  write_file(tile, truncated_png(8000, 8000));
  auto terrain = open_dataset(ds, std::make_shared<TileCache>(1 << 20));
  const std::string e = tile_error(*terrain, 0, 0, 0);
  EXPECT_EQ(e, tile + ": tile is 8000x8000 but the manifest implies 128x128");
}

TEST_F(TileHeader, ATileOfTheWrongDepthIsRefusedFromItsHeader) {
  const std::string tile = tile_path(ds, 0, 1, 0, false);
  write_file(tile, truncated_png(128, 128, 8));
  auto terrain = open_dataset(ds, std::make_shared<TileCache>(1 << 20));
  EXPECT_EQ(tile_error(*terrain, 0, 1, 0), tile + ": tile is 8-bit but the manifest says 16");
}

TEST_F(TileHeader, AFailureIsRememberedUntilTheFileChanges) {
  const std::string tile = tile_path(ds, 0, 0, 0, false);
  std::ifstream original_file(tile, std::ios::binary);
  const std::string original(std::istreambuf_iterator<char>(original_file), {});
  write_file(tile, truncated_png(8000, 8000));
  struct stat st {};
  ASSERT_EQ(::stat(tile.c_str(), &st), 0);
  auto terrain = open_dataset(ds, std::make_shared<TileCache>(1 << 20));
  EXPECT_NE(tile_error(*terrain, 0, 0, 0).find("8000x8000"), std::string::npos);

  // Other bytes of the same size, mtime put back: the file looks unchanged, so the remembered
  // failure answers (the new header is not read).
  write_file(tile, truncated_png(9000, 9000));
  const std::array<timespec, 2> times{st.st_atim, st.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, tile.c_str(), times.data(), 0), 0);
  EXPECT_NE(tile_error(*terrain, 0, 0, 0).find("8000x8000"), std::string::npos);

  // Its mtime changed: read again.
  const std::array<timespec, 2> later{timespec{st.st_mtim.tv_sec + 5, 0}, timespec{st.st_mtim.tv_sec + 5, 0}};
  ASSERT_EQ(::utimensat(AT_FDCWD, tile.c_str(), later.data(), 0), 0);
  EXPECT_NE(tile_error(*terrain, 0, 0, 0).find("9000x9000"), std::string::npos);

  // The good tile back (another size): it loads.
  write_file(tile, original);
  EXPECT_EQ(tile_error(*terrain, 0, 0, 0), "");
}
