#pragma once
// A thread of its own that runs one task at a time beside the caller: run() hands a task over,
// wait() waits for it and rethrows its error. For work that must stay on one thread from task to
// task: a GDAL dataset handle read from the thread that opened it (GDAL's VRT sources keep a
// pool of opened files per thread, so a handle read from changing threads opens and decodes its
// files again on each).
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace voxel::ingest_detail {

class SideThread {
 public:
  SideThread();
  // Waits for the task being run (its error is dropped), then stops the thread.
  ~SideThread();
  SideThread(const SideThread&) = delete;
  SideThread& operator=(const SideThread&) = delete;
  // Waits for the previous task (dropping nothing: call wait() first to see its error), then starts this one.
  void run(std::function<void()> task);
  // Waits until the task handed over is done; rethrows what it threw.
  void wait();

 private:
  void loop();
  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> task_;  // handed over, not yet started
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts once the state above exists
};

}  // namespace voxel::ingest_detail
