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
