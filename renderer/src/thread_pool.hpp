#pragma once
// A small fixed pool that runs `task(i)` for i in [0, n) on every core; the calling thread works
// too. One pool per process, created on first use.
#include <functional>

namespace voxel {

// Runs task(0..n-1) on up to `threads` threads (0: every core). Exceptions from tasks are
// rethrown (the first one) after all tasks finished.
void parallel_for(int n, int threads, const std::function<void(int)>& task);

}  // namespace voxel
