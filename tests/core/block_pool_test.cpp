// The pool of tile-sized blocks: blocks of a size are distinct, writable throughout and reused
// once freed; blocks of a huge page or more are buffers of their own; the allocator of the
// unzeroed vectors hands out and takes back large buffers.
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <vector>

#include "voxel/core/block_pool.hpp"
#include "voxel/core/image.hpp"

using namespace voxel;

TEST(BlockPool, BlocksAreDistinctWritableAndReusedOnceFreed) {
  const std::size_t bytes = 512 * 1024 - 24;  // not a power of two: rounds up to 512 KiB
  std::vector<void*> blocks;
  for (int i = 0; i < 9; ++i) {  // more than one huge page's worth (four)
    void* p = allocate_block(bytes);
    std::memset(p, i, bytes);
    blocks.push_back(p);
  }
  EXPECT_EQ(std::set<void*>(blocks.begin(), blocks.end()).size(), blocks.size());
  for (int i = 0; i < 9; ++i) EXPECT_EQ(static_cast<unsigned char*>(blocks[i])[bytes - 1], i);
  free_block(blocks[3], bytes);
  EXPECT_EQ(allocate_block(bytes), blocks[3]);  // the free list gives the block back
  for (void* p : blocks) free_block(p, bytes);
}

TEST(BlockPool, LargeAndSmallBlocks) {
  for (std::size_t bytes : {std::size_t(1), std::size_t(4096), std::size_t(3) << 20}) {
    const std::size_t n = bytes / 8 + 1;
    auto a = make_block_array<std::uint64_t>(n);
    for (std::size_t i = 0; i < n; ++i) a[i] = i;
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += a[i];
    EXPECT_EQ(sum, n * (n - 1) / 2) << bytes;
  }
  free_block(nullptr, 100);  // no-op
}

TEST(BlockPool, LargeBlocksAreReusedOnceFreed) {
  const std::size_t bytes = (std::size_t(5) << 20) + 123;  // three huge pages
  void* a = allocate_block(bytes);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % kHugePageBytes, 0u);
  std::memset(a, 1, bytes);
  free_block(a, bytes);
  void* b = allocate_block(bytes - 1000);  // the same whole huge pages
  EXPECT_EQ(a, b);
  void* c = allocate_block(bytes);  // none free of that size now: a new one
  EXPECT_NE(c, b);
  free_block(b, bytes - 1000);
  free_block(c, bytes);
}

// The reserve: whole huge pages, once per process; blocks of a huge page or more and fresh pages
// for small blocks are cut from it first, and reserve blocks freed are kept, never unmapped.
TEST(BlockPool, BlocksAreCutFromTheReserveFirst) {
  const std::size_t mib = std::size_t(1) << 20;
  ASSERT_EQ(reserve_left(), 0u);                // (no other test here reserves)
  EXPECT_EQ(reserve_blocks(5 * mib), 6 * mib);  // rounded up to whole huge pages
  EXPECT_EQ(reserve_blocks(8 * mib), 0u);       // only the first call reserves
  EXPECT_EQ(reserve_left(), 6 * mib);
  void* large = allocate_block(3 * mib);  // two huge pages
  EXPECT_EQ(reserve_left(), 2 * mib);
  std::memset(large, 3, 3 * mib);
  free_block(large, 3 * mib);
  EXPECT_EQ(allocate_block(3 * mib), large);  // kept, and given back before the rest of the reserve
  EXPECT_EQ(reserve_left(), 2 * mib);
  void* small = allocate_block(96 * 1024);  // a size no other test uses: a new page cut into 128 KiB blocks
  EXPECT_EQ(reserve_left(), 0u);
  std::memset(small, 4, 96 * 1024);
  void* beyond = allocate_block(3 * mib);  // the reserve is spent: fresh huge pages
  EXPECT_NE(beyond, large);
  std::memset(beyond, 5, 3 * mib);
  EXPECT_EQ(static_cast<unsigned char*>(large)[3 * mib - 1], 3);
  free_block(beyond, 3 * mib);
  free_block(small, 96 * 1024);
  free_block(large, 3 * mib);
}

TEST(BlockPool, UnzeroedVectorsOfHugePageBuffers) {
  std::vector<std::uint8_t, UninitializedAllocator<std::uint8_t>> v;
  v.resize(std::size_t(3) << 20);  // a large buffer: two huge pages
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePageBytes, 0u);
  std::memset(v.data(), 7, v.size());
  v.resize(100);
  v.shrink_to_fit();  // back to an ordinary allocation
  EXPECT_EQ(v[99], 7);
}
