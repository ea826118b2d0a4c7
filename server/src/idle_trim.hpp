#pragma once
// Returns freed heap memory to the OS once the server has been idle for a moment (issue 31): a
// burst of large renders leaves each worker's malloc arena holding what it freed, which glibc
// keeps (M_TRIM_THRESHOLD is high so that busy requests do not fault their pages in again).
// malloc_trim runs once per idle period, never between requests that follow each other closely.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace voxel::server {

class IdleTrim {
 public:
  explicit IdleTrim(std::chrono::milliseconds idle);
  ~IdleTrim();
  IdleTrim(const IdleTrim&) = delete;
  IdleTrim& operator=(const IdleTrim&) = delete;
  // A request was answered: trim after `idle` with no other.
  void note_request();
  int trims() const;

 private:
  void loop();
  const std::chrono::milliseconds idle_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t requests_ = 0;  // answered so far
  int trims_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace voxel::server
