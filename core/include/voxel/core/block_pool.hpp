#pragma once
// Tile-sized buffers (a packed tile is 512 KiB) from a process-wide pool: blocks of a power-of-two
// size carved from 2 MiB transparent huge pages and kept on a free list when
// released, never handed back to the OS. A fresh process fills a huge page with four packed tiles
// for one fault and one clear, instead of 128 page faults a tile (~10 us each on the development
// VM); a long-running one reuses blocks whose pages are already mapped. The pool holds at most
// the peak of what was in use at once (which the tile cache's budget bounds). Blocks of a huge page
// or more are whole huge pages, and up to 128 MiB of freed ones are kept for reuse (a frame is a
// new buffer per request: fresh, it costs a clear per 2 MiB; reused, nothing).
#include <cstddef>
#include <memory>

namespace voxel {

constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;
// Buffers from this size up are worth a pool block (image.hpp's UninitializedAllocator).
constexpr std::size_t kLargeBufferBytes = std::size_t(1) << 20;

// A block of at least `bytes`; release with free_block(p, bytes). Thread-safe.
void* allocate_block(std::size_t bytes);
void free_block(void* p, std::size_t bytes) noexcept;

// Frees kept large blocks (none cut from the reserve), the largest first, until at most
// `keep_bytes` of them are left; returns the bytes freed. An idle server calls it so that a burst
// of large frames does not hold 128 MiB for good (issue 31), while a warm view's frames stay.
std::size_t release_kept_blocks(std::size_t keep_bytes);

// Maps and faults in `bytes` (rounded up to whole huge pages) from which later blocks are cut
// before any fresh memory is mapped: a server calls it once at start, so that its first requests
// do not pay the first touch of their memory (on the development VM 0.4-1.5 ms per fresh 2 MiB
// page, a quarter of a cold view's render). The reserve is never handed back. Only the first call
// reserves; it returns the bytes reserved (0 on later calls).
std::size_t reserve_blocks(std::size_t bytes);
// What is left of the reserve.
std::size_t reserve_left();

// A block holding n T, uninitialised (T trivially constructible), released when the last owner goes.
template <class T>
std::shared_ptr<T[]> make_block_array(std::size_t n) {
  const std::size_t bytes = n * sizeof(T);
  return std::shared_ptr<T[]>(static_cast<T*>(allocate_block(bytes)), [bytes](T* p) { free_block(p, bytes); });
}

}  // namespace voxel
