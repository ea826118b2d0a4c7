#pragma once
// Faulting in a fresh large buffer in one system call instead of one page fault per 4 KiB page
// touched. On the development VM a page fault costs several microseconds (its trap and the
// hypervisor's interrupt bookkeeping were a third of a cold view's render: perf, issue 9), so a
// 512 KiB packed tile took ~128 of them; MADV_POPULATE_WRITE (Linux 5.14) maps them all at once.
// Only whole pages inside [p, p + bytes) are populated; on older kernels this does nothing.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <new>

namespace voxel {

inline void prefault(void* p, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  static const std::uintptr_t page = std::uintptr_t(sysconf(_SC_PAGESIZE));
  const std::uintptr_t begin = (std::uintptr_t(p) + page - 1) / page * page;
  const std::uintptr_t end = (std::uintptr_t(p) + bytes) / page * page;
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)bytes;
#endif
}

// Fresh large buffers (1 MiB and up) in 2 MiB transparent huge pages where the kernel allows it
// (THP in "madvise" mode, Debian's default): a huge page costs one fault and one 2 MiB clear, 4 KiB
// pages one fault each (~10 us on the development VM: a fresh 30 MB buffer took 110 ms in 4 KiB
// pages, 3-11 ms in huge pages). Sizes round up to whole huge pages, so that the kernel can use
// them throughout; at most 2x for a 1 MiB buffer, which is why smaller ones are left alone.
constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;
constexpr std::size_t kLargeBufferBytes = std::size_t(1) << 20;

inline std::size_t large_buffer_size(std::size_t bytes) {
  return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
}

// Storage for `bytes`; release with free_buffer(p, bytes).
inline void* allocate_buffer(std::size_t bytes) {
  if (bytes < kLargeBufferBytes) return ::operator new(bytes);
  const std::size_t size = large_buffer_size(bytes);
  void* p = ::operator new(size, std::align_val_t(kHugePageBytes));
#ifdef MADV_HUGEPAGE
  madvise(p, size, MADV_HUGEPAGE);  // a hint: without THP the buffer is ordinary pages
#endif
  return p;
}

inline void free_buffer(void* p, std::size_t bytes) {
  if (bytes < kLargeBufferBytes)
    ::operator delete(p);
  else
    ::operator delete(p, std::align_val_t(kHugePageBytes));
}

// v.resize(n), new storage faulted in first (when it is a fresh allocation).
template <class Vector>
void resize_prefaulted(Vector& v, std::size_t n) {
  if (n > v.capacity()) {
    v.reserve(n);
    prefault(v.data(), n * sizeof(*v.data()));
  }
  v.resize(n);
}

}  // namespace voxel
