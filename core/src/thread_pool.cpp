#include "voxel/core/thread_pool.hpp"

#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <fstream>
#include <list>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace voxel {

namespace {

// cgroup v2 cpu.max ("quota period" or "max period") or v1 cfs files; 0 when unlimited/unknown.
int cgroup_cpu_limit() {
  std::ifstream v2("/sys/fs/cgroup/cpu.max");
  std::string quota;
  double period = 0;
  if (v2 >> quota >> period) {
    if (quota == "max" || period <= 0) return 0;
    return std::max(1, int(std::ceil(std::stod(quota) / period)));
  }
  std::ifstream q1("/sys/fs/cgroup/cpu/cpu.cfs_quota_us"), p1("/sys/fs/cgroup/cpu/cpu.cfs_period_us");
  double q = 0, p = 0;
  if (q1 >> q && p1 >> p && q > 0 && p > 0) return std::max(1, int(std::ceil(q / p)));
  return 0;
}

// A job is a shared counter of task indices; the caller and up to `helpers` workers drain it.
struct Job {
  const std::function<void(int)>* task = nullptr;
  int n = 0;
  std::atomic<int> next{0};
  int helpers = 0;           // workers still wanted, guarded by the pool mutex
  int active = 0;            // workers inside drain(), guarded by the pool mutex
  std::exception_ptr error;  // of the lowest task that threw: the same error whatever the timing
  int error_task = 0;
  std::mutex error_mutex;

  void drain() {
    for (int i; (i = next.fetch_add(1)) < n;) {
      try {
        (*task)(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error || i < error_task) {
          error = std::current_exception();
          error_task = i;
        }
      }
    }
  }
  bool wants_help() const { return helpers > 0 && next.load() < n; }
};

// One set of workers shared by every concurrent caller: jobs wait in a list (oldest first) and an
// idle worker joins the oldest job that still wants help. The caller always works on its own job,
// so a job never waits for another one to finish (no process-wide "one job at a time").
class Pool {
 public:
  // `workers` threads; at nice `nice` when > 0 (raising one's own nice needs no privilege).
  Pool(int workers, int nice) {
    for (int i = 0; i < workers; ++i)
      workers_.emplace_back([this, nice] {
        if (nice > 0) setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), nice);
        work();
      });
  }
  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }
  int workers() const { return int(workers_.size()); }
  int size() const { return workers() + 1; }  // with a caller that works

  // The caller drains the job with the workers (caller_works) or only waits for them.
  void run(int n, int helpers, const std::function<void(int)>& task, bool caller_works = true) {
    Job job;
    job.task = &task;
    job.n = n;
    job.helpers = helpers;
    std::list<Job*>::iterator it;
    {
      std::lock_guard lock(mutex_);
      it = jobs_.insert(jobs_.end(), &job);
    }
    if (helpers == 1)
      wake_.notify_one();
    else
      wake_.notify_all();
    if (caller_works) job.drain();
    std::unique_lock lock(mutex_);
    // Every index taken (next >= n) and no worker still inside: every task has run.
    done_.wait(lock, [&] { return job.next.load() >= job.n && job.active == 0; });
    jobs_.erase(it);
    if (job.error) std::rethrow_exception(job.error);
  }

 private:
  Job* pick() {
    for (Job* j : jobs_)
      if (j->wants_help()) return j;
    return nullptr;
  }

  void work() {
    std::unique_lock lock(mutex_);
    for (;;) {
      Job* job = nullptr;
      wake_.wait(lock, [&] { return stop_ || (job = pick()) != nullptr; });
      if (stop_) return;
      --job->helpers;
      ++job->active;
      lock.unlock();
      job->drain();
      lock.lock();
      if (--job->active == 0) done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::list<Job*> jobs_;
  bool stop_ = false;
};

Pool& pool() {
  static Pool p(usable_cpus() - 1, 0);
  return p;
}

Pool& background_pool() {
  static Pool p(usable_cpus(), kBackgroundNice);
  return p;
}

}  // namespace

int usable_cpus() {
  int n = 0;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) n = CPU_COUNT(&set);
  if (n <= 0) n = int(std::max(1u, std::thread::hardware_concurrency()));
  const int quota = cgroup_cpu_limit();
  if (quota > 0) n = std::min(n, quota);
  return std::max(1, n);
}

int pool_threads() { return pool().size(); }

void parallel_for(int n, int threads, const std::function<void(int)>& task, JobPriority priority) {
  if (n <= 0) return;
  if (priority == JobPriority::background) {
    Pool& p = background_pool();
    const int want = threads <= 0 ? p.workers() : std::min(threads, p.workers());
    p.run(n, std::max(1, std::min(want, n)), task, false);
    return;
  }
  int want = threads <= 0 ? pool_threads() : std::min(threads, pool_threads());
  if (want <= 1 || n == 1) {
    for (int i = 0; i < n; ++i) task(i);
    return;
  }
  pool().run(n, std::min(want, n) - 1, task);
}

}  // namespace voxel
