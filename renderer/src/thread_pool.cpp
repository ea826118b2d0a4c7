#include "thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace voxel {

namespace {

// Workers sleep on a condition variable; a job is a shared counter of task indices.
class Pool {
 public:
  Pool() {
    unsigned n = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned i = 1; i < n; ++i) workers_.emplace_back([this] { work(); });
  }
  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }
  int size() const { return int(workers_.size()) + 1; }

  void run(int n, int helpers, const std::function<void(int)>& task) {
    std::unique_lock run_lock(run_mutex_);  // one job at a time; concurrent callers wait their turn
    Job job;
    job.task = &task;
    job.n = n;
    {
      std::lock_guard lock(mutex_);
      job_ = &job;
      helpers_wanted_ = helpers;
      ++generation_;
    }
    wake_.notify_all();
    drain(job);
    std::unique_lock lock(mutex_);
    job_ = nullptr;
    done_.wait(lock, [&] { return job.active == 0; });
    if (job.error) std::rethrow_exception(job.error);
  }

 private:
  struct Job {
    const std::function<void(int)>* task = nullptr;
    int n = 0;
    std::atomic<int> next{0};
    int active = 0;  // helpers inside drain(), guarded by mutex_
    std::exception_ptr error;
    std::mutex error_mutex;
  };

  static void drain(Job& job) {
    for (int i; (i = job.next.fetch_add(1)) < job.n;) {
      try {
        (*job.task)(i);
      } catch (...) {
        std::lock_guard lock(job.error_mutex);
        if (!job.error) job.error = std::current_exception();
      }
    }
  }

  void work() {
    unsigned long seen = 0;
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && job_ && helpers_wanted_ > 0); });
      if (stop_) return;
      seen = generation_;
      --helpers_wanted_;
      Job* job = job_;
      ++job->active;
      lock.unlock();
      drain(*job);
      lock.lock();
      if (--job->active == 0) done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_, run_mutex_;
  std::condition_variable wake_, done_;
  Job* job_ = nullptr;
  int helpers_wanted_ = 0;
  unsigned long generation_ = 0;
  bool stop_ = false;
};

Pool& pool() {
  static Pool p;
  return p;
}

}  // namespace

void parallel_for(int n, int threads, const std::function<void(int)>& task) {
  if (n <= 0) return;
  Pool& p = pool();
  int want = threads <= 0 ? p.size() : std::min(threads, p.size());
  if (want <= 1 || n == 1) {
    for (int i = 0; i < n; ++i) task(i);
    return;
  }
  p.run(n, want - 1, task);
}

}  // namespace voxel
