#pragma once
// One worker pool per process, created on first use and shared by every concurrent render and
// image encoder: each `parallel_for` is a job that the calling thread works on itself while idle
// workers join it, so two renders at once run side by side instead of one after the other.
#include <functional>

namespace voxel {

// How a job shares the CPUs with others: `interactive` jobs run on the shared pool with the caller
// working too; `background` jobs run only on a second set of workers at the lowest CPU priority
// (nice 19) while the caller waits, so that a slow render (`reference`, `high`) takes what the
// interactive ones leave instead of half of every core.
enum class JobPriority { interactive, background };

// Runs task(0..n-1) on up to `threads` threads (0: every usable CPU), the caller among them for
// interactive jobs. Exceptions from tasks are rethrown (the first one) after all tasks finished.
void parallel_for(int n, int threads, const std::function<void(int)>& task,
                  JobPriority priority = JobPriority::interactive);

// CPUs this process may use: sched_getaffinity's count, capped by a cgroup CPU quota (ceil of
// quota / period) when there is one. Never hardware_concurrency alone (containers see the host).
int usable_cpus();
// Threads of the shared pool (workers + the caller): usable_cpus() when the pool was created.
int pool_threads();

}  // namespace voxel
