#pragma once
// One worker pool per process, created on first use and shared by every concurrent render and
// image encoder: each `parallel_for` is a job that the calling thread works on itself while idle
// workers join it, so two renders at once run side by side instead of one after the other.
#include <functional>

namespace voxel {

// How a job shares the CPUs with others: `interactive` jobs run on the shared pool with the caller
// working too; `background` jobs run only on a second set of workers at a low CPU priority
// (kBackgroundNice) while the caller waits, so that a slow render (`reference`, `high`) takes
// little more than what the interactive ones leave instead of half of every core.
enum class JobPriority { interactive, background };

// The background workers' nice value. Linux gives a nice-10 thread weight 110 against 1024 at nice
// 0: about a tenth of a core that interactive work keeps busy, so a background job still finishes
// under sustained interactive load. At nice 19 (weight 15, 1.5 %) a 160x90 `reference` render took
// 10-11 s in scripts/soak.sh (beside a nice-19 compile) and most met the lane's deadline; at 10,
// 2.6 s.
constexpr int kBackgroundNice = 10;

// Runs task(0..n-1) on up to `threads` threads (0: every usable CPU), the caller among them for
// interactive jobs. An exception from a task is rethrown after all tasks finished: that of the
// lowest task that threw, so that a job with several failures (a view over several bad tiles)
// reports the same one on every run, as it does on one thread (which stops at the first).
void parallel_for(int n, int threads, const std::function<void(int)>& task,
                  JobPriority priority = JobPriority::interactive);

// CPUs this process may use: sched_getaffinity's count, capped by a cgroup CPU quota (ceil of
// quota / period) when there is one. Never hardware_concurrency alone (containers see the host).
int usable_cpus();
// Threads of the shared pool (workers + the caller): usable_cpus() when the pool was created.
int pool_threads();

}  // namespace voxel
