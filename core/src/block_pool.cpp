// The pool of tile-sized blocks (see block_pool.hpp).
#include "voxel/core/block_pool.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <functional>
#include <map>
#include <mutex>
#include <new>
#include <vector>

namespace voxel {

namespace {

constexpr std::size_t kMinBlock = 4096;

// Whole 2 MiB transparent huge pages where the kernel allows it (THP in "madvise" mode, Debian's
// default): a huge page costs one fault and one 2 MiB clear, 4 KiB pages one fault each (~10 us on
// the development VM: a fresh 30 MB buffer took 110 ms in 4 KiB pages, 3-11 ms in huge pages).
std::size_t whole_huge_pages(std::size_t bytes) {
  return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
}

void* fresh_huge_pages(std::size_t whole) {
  void* p = ::operator new(whole, std::align_val_t(kHugePageBytes));
#ifdef MADV_HUGEPAGE
  madvise(p, whole, MADV_HUGEPAGE);  // a hint: without THP the buffer is ordinary pages
#endif
  return p;
}

void free_huge_pages(void* p) { ::operator delete(p, std::align_val_t(kHugePageBytes)); }

// Freed large blocks kept for reuse, at most this many bytes in all: a render's frame is a new
// buffer per request, and a fresh one (even in huge pages) costs a page clear per 2 MiB.
constexpr std::size_t kKeepLargeBytes = std::size_t(128) << 20;

// One free list per power-of-two size below a huge page; larger blocks (whole huge pages) kept by
// size up to kKeepLargeBytes (those cut from the reserve always: they cannot be freed alone).
struct Pool {
  std::mutex mutex;
  std::multimap<std::size_t, void*> large;
  std::size_t large_kept = 0;
  std::vector<void*> free[std::bit_width(kHugePageBytes)];
  std::size_t carved[std::bit_width(kHugePageBytes)] = {};  // blocks made per size
  std::byte *reserve_begin = nullptr, *reserve_next = nullptr, *reserve_end = nullptr;

  // `whole` bytes of faulted-in huge pages from the reserve, or null when it has not that many.
  void* from_reserve(std::size_t whole) {
    if (std::size_t(reserve_end - reserve_next) < whole) return nullptr;
    void* block = reserve_next;
    reserve_next += whole;
    return block;
  }
  bool in_reserve(const void* block) const {
    const std::less<const void*> before;  // (a total order also for pointers outside the reserve)
    return !before(block, reserve_begin) && before(block, reserve_end);
  }
  void* fresh(std::size_t whole) {
    if (void* block = from_reserve(whole)) return block;
    return fresh_huge_pages(whole);
  }
};

Pool& pool() {
  static Pool* p = new Pool;  // never destroyed: blocks may be freed during static destruction
  return *p;
}

std::size_t block_size(std::size_t bytes) { return std::bit_ceil(std::max(bytes, kMinBlock)); }

}  // namespace

void* allocate_block(std::size_t bytes) {
  const std::size_t size = block_size(bytes);
  Pool& p = pool();
  if (size >= kHugePageBytes) {
    const std::size_t whole = whole_huge_pages(bytes);
    {
      std::lock_guard lock(p.mutex);
      if (auto it = p.large.find(whole); it != p.large.end()) {
        void* block = it->second;
        p.large.erase(it);
        if (!p.in_reserve(block)) p.large_kept -= whole;
        return block;
      }
      if (void* block = p.from_reserve(whole)) return block;
    }
    return fresh_huge_pages(whole);
  }
  const int k = std::bit_width(size) - 1;
  std::vector<void*>& list = p.free[k];
  std::lock_guard lock(p.mutex);
  if (list.empty()) {  // a fresh huge page cut into blocks of this size
    auto* page = static_cast<std::byte*>(p.fresh(kHugePageBytes));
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
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  if (size >= kHugePageBytes) {
    const std::size_t whole = whole_huge_pages(bytes);
    const bool reserved = p.in_reserve(block);
    if (reserved || p.large_kept + whole <= kKeepLargeBytes) {
      try {
        p.large.emplace(whole, block);
        if (!reserved) p.large_kept += whole;
        return;
      } catch (const std::bad_alloc&) {  // no room for the list's node: free it instead
      }
    }
    if (!reserved) free_huge_pages(block);  // (a reserve block without a node is lost, not freed)
    return;
  }
  p.free[std::bit_width(size) - 1].push_back(block);  // within the capacity reserved when carved
}

std::size_t release_kept_blocks(std::size_t keep_bytes) {
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  std::size_t freed = 0;
  for (auto it = p.large.end(); it != p.large.begin() && p.large_kept > keep_bytes;) {
    --it;
    if (p.in_reserve(it->second)) continue;
    free_huge_pages(it->second);
    p.large_kept -= it->first;
    freed += it->first;
    it = p.large.erase(it);
  }
  return freed;
}

std::size_t reserve_blocks(std::size_t bytes) {
  const std::size_t whole = whole_huge_pages(bytes);
  Pool& p = pool();
  {
    std::lock_guard lock(p.mutex);
    if (p.reserve_begin || whole == 0) return 0;
  }
  auto* region = static_cast<std::byte*>(fresh_huge_pages(whole));
  // One write a 4 KiB page faults it in (the whole huge page where the kernel gives one).
  for (std::size_t off = 0; off < whole; off += 4096) static_cast<volatile std::byte*>(region)[off] = std::byte{0};
  std::lock_guard lock(p.mutex);
  if (p.reserve_begin) {  // another thread reserved first
    free_huge_pages(region);
    return 0;
  }
  p.reserve_begin = p.reserve_next = region;
  p.reserve_end = region + whole;
  return whole;
}

std::size_t reserve_left() {
  Pool& p = pool();
  std::lock_guard lock(p.mutex);
  return std::size_t(p.reserve_end - p.reserve_next);
}

}  // namespace voxel
