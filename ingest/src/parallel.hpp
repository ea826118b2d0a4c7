#pragma once
// Splits rows [0, n) into contiguous blocks run on core's shared pool (voxel/core/thread_pool.hpp),
// so ingest uses the CPUs the process may use (affinity, cgroup quota), not the host's count.
// fn(r0, r1) must only write its own rows. Small jobs (fewer than min_rows rows per thread) run
// on fewer threads. The blocks do not depend on the thread count's timing: block t of `threads`
// is rows [n t / threads, n (t + 1) / threads).
#include <algorithm>

#include "voxel/core/thread_pool.hpp"

namespace voxel::ingest_detail {

template <class Fn>
void parallel_rows(int n, Fn&& fn, int min_rows = 16) {
  const int threads = std::max(1, std::min(pool_threads(), n / std::max(1, min_rows)));
  if (threads == 1) {
    fn(0, n);
    return;
  }
  parallel_for(threads, threads, [&](int t) { fn(n * t / threads, n * (t + 1) / threads); });
}

}  // namespace voxel::ingest_detail
