#include "idle_trim.hpp"

#include <malloc.h>

#include "voxel/core/block_pool.hpp"

namespace voxel::server {

namespace {
// The block pool's kept frames left across an idle period: a warm 1280x720 view's (its RGB frame
// and depth, a few huge pages each) stay, a burst's 4K frames (26-34 MB each) go.
constexpr std::size_t kKeepIdleBytes = std::size_t(16) << 20;
}  // namespace

IdleTrim::IdleTrim(std::chrono::milliseconds idle) : idle_(idle), thread_([this] { loop(); }) {}

IdleTrim::~IdleTrim() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void IdleTrim::note_request() {
  {
    std::lock_guard lock(mutex_);
    ++requests_;
  }
  cv_.notify_all();
}

int IdleTrim::trims() const {
  std::lock_guard lock(mutex_);
  return trims_;
}

void IdleTrim::loop() {
  std::unique_lock lock(mutex_);
  std::uint64_t trimmed_at = 0;  // the count of requests answered at the last trim
  while (true) {
    cv_.wait(lock, [&] { return stop_ || requests_ != trimmed_at; });
    if (stop_) return;
    const std::uint64_t seen = requests_;
    // Another request (or stop) within `idle_`: not idle yet, wait again.
    if (cv_.wait_for(lock, idle_, [&] { return stop_ || requests_ != seen; })) continue;
    lock.unlock();
    release_kept_blocks(kKeepIdleBytes);
    malloc_trim(0);
    lock.lock();
    ++trims_;
    trimmed_at = seen;
  }
}

}  // namespace voxel::server
