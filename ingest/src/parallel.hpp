#pragma once
// Splits rows [0, n) into contiguous blocks run on up to hardware_concurrency() threads (the
// caller's thread takes the first). fn(r0, r1) must only write its own rows. Small jobs (fewer
// than min_rows rows per thread) run on fewer threads.
#include <algorithm>
#include <thread>
#include <vector>

namespace voxel::ingest_detail {

template <class Fn>
void parallel_rows(int n, Fn&& fn, int min_rows = 16) {
  const int hw = std::max(1, int(std::thread::hardware_concurrency()));
  const int threads = std::max(1, std::min(hw, n / std::max(1, min_rows)));
  if (threads == 1) {
    fn(0, n);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&fn, n, t, threads] { fn(n * t / threads, n * (t + 1) / threads); });
  fn(0, n / threads);
  for (auto& th : pool) th.join();
}

}  // namespace voxel::ingest_detail
