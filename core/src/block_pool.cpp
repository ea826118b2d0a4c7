// The pool of tile-sized blocks (see block_pool.hpp).
#include "voxel/core/block_pool.hpp"

#include <algorithm>
#include <bit>
#include <mutex>
#include <vector>

#include "voxel/core/prefault.hpp"

namespace voxel {

namespace {

constexpr std::size_t kMinBlock = 4096;

// One free list per power-of-two size below a huge page; larger blocks are buffers of their own.
struct Pool {
  std::mutex mutex;
  std::vector<void*> free[std::bit_width(kHugePageBytes)];
  std::size_t carved[std::bit_width(kHugePageBytes)] = {};  // blocks made per size
};

Pool& pool() {
  static Pool* p = new Pool;  // never destroyed: blocks may be freed during static destruction
  return *p;
}

std::size_t block_size(std::size_t bytes) { return std::bit_ceil(std::max(bytes, kMinBlock)); }

}  // namespace

void* allocate_block(std::size_t bytes) {
  const std::size_t size = block_size(bytes);
  if (size >= kHugePageBytes) return allocate_buffer(bytes);
  Pool& p = pool();
  const int k = std::bit_width(size) - 1;
  std::vector<void*>& list = p.free[k];
  std::lock_guard lock(p.mutex);
  if (list.empty()) {  // a fresh huge page cut into blocks of this size
    auto* page = static_cast<std::byte*>(allocate_buffer(kHugePageBytes));
    p.carved[k] += kHugePageBytes / size;
    list.reserve(p.carved[k]);  // so that free_block's push_back never allocates
    for (std::size_t off = kHugePageBytes; off > 0; off -= size) list.push_back(page + off - size);
  }
  void* block = list.back();
  list.pop_back();
  return block;
}

void free_block(void* block, std::size_t bytes) noexcept {
  if (!block) return;
  const std::size_t size = block_size(bytes);
  if (size >= kHugePageBytes) return free_buffer(block, bytes);
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  p.free[std::bit_width(size) - 1].push_back(block);  // within the capacity reserved when carved
}

}  // namespace voxel
