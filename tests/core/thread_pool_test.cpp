// The worker pools (core/src/thread_pool.cpp): an interactive job runs every task, the
// caller among the threads; a background job runs every task on the low-priority workers only
// (kBackgroundNice, never the caller), rethrows a task's exception, and runs while an interactive job does.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "voxel/core/thread_pool.hpp"

using namespace voxel;

namespace {

int nice_of_this_thread() {
  errno = 0;
  return getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
}

TEST(ThreadPool, InteractiveJobRunsEveryTaskOnce) {
  std::vector<std::atomic<int>> runs(1000);
  parallel_for(int(runs.size()), 0, [&](int i) { ++runs[i]; });
  for (const auto& r : runs) ASSERT_EQ(r.load(), 1);
}

TEST(ThreadPool, BackgroundJobRunsOnNice19WorkersOnly) {
  const pid_t caller = gettid();
  const int caller_nice = nice_of_this_thread();
  std::vector<std::atomic<int>> runs(500);
  std::mutex m;
  std::set<int> nices;
  std::atomic<int> on_caller{0};
  parallel_for(
      int(runs.size()), 0,
      [&](int i) {
        ++runs[i];
        if (gettid() == caller) ++on_caller;
        std::lock_guard lock(m);
        nices.insert(nice_of_this_thread());
      },
      JobPriority::background);
  for (const auto& r : runs) ASSERT_EQ(r.load(), 1);
  EXPECT_EQ(on_caller.load(), 0);
  EXPECT_EQ(nices, std::set<int>{kBackgroundNice});
  EXPECT_EQ(nice_of_this_thread(), caller_nice);  // the caller's priority is untouched
}

TEST(ThreadPool, BackgroundJobRethrowsTheFirstError) {
  std::atomic<int> ran{0};
  EXPECT_THROW(parallel_for(
                   64, 0,
                   [&](int i) {
                     ++ran;
                     if (i == 7) throw std::runtime_error("task 7");
                   },
                   JobPriority::background),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 64);  // the others still ran: the job finishes before the rethrow
}

TEST(ThreadPool, TheLowestFailingTasksErrorIsRethrownWhateverFailsFirst) {
  // Task 3 throws after task 40 has thrown (it waits for it): the error is still task 3's, as
  // on one thread, where the job stops at task 3. With one CPU the tasks run in order and task 40
  // never throws first: nothing to check.
  if (usable_cpus() < 2) GTEST_SKIP() << "one CPU: the tasks run one after the other";
  for (JobPriority priority : {JobPriority::interactive, JobPriority::background}) {
    std::atomic<bool> late_thrown{false};
    std::string message;
    try {
      parallel_for(
          64, 2,
          [&](int i) {
            if (i == 40) {
              late_thrown = true;
              throw std::runtime_error("task 40");
            }
            if (i == 3) {
              for (int spin = 0; spin < 2000 && !late_thrown; ++spin)
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
              throw std::runtime_error("task 3");
            }
          },
          priority);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    EXPECT_EQ(message, "task 3") << (priority == JobPriority::interactive ? "interactive" : "background");
  }
}

TEST(ThreadPool, BackgroundAndInteractiveJobsRunAtOnce) {
  // A background job that waits for an interactive one to have run: if jobs ran one at a time (a
  // process-wide lock, as before issue 9) the interactive job would wait for the background one,
  // which waits for it, and this would never finish.
  std::atomic<bool> interactive_done{false};
  std::thread slow([&] {
    parallel_for(
        2, 1,
        [&](int) {
          while (!interactive_done.load()) std::this_thread::yield();
        },
        JobPriority::background);
  });
  std::atomic<int> n{0};
  parallel_for(100, 0, [&](int) { ++n; });
  interactive_done = true;
  slow.join();
  EXPECT_EQ(n.load(), 100);
}

}  // namespace
