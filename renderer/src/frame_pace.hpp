#pragma once
// A budgeted render's pacing inside the frame (issue 28, docs/camera.md "A time budget"): instead
// of predicting a view's time, the sweep reads the clock every few depth steps and widens the
// tolerance for the rest of its strip when it is behind the budget's schedule for the depth done
// so far, or narrows it when ahead. FramePace is the render's (one per render() call, shared by
// its strips); StripPace is one strip's, owned by the thread that sweeps it.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>

namespace voxel {

class FramePace;

// One strip's controller. The tolerance is 2^(k / 8) px, k an integer in [kMinStep, kMaxStep]
// (the budget's grid and range, voxel/render/budget.hpp), so that equal choices print equally.
class StripPace {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kMinStep = -32, kMaxStep = 64;  // 1/16 .. 256 px
  // Reports the strip's tolerances to `frame` when it ends (the destructor).
  StripPace(FramePace& frame, double allowance_ms, int step);
  StripPace(const StripPace&) = delete;
  StripPace& operator=(const StripPace&) = delete;
  ~StripPace();

  // At step i of `count` in the schedule: the tolerance for the steps after it, px. Behind the
  // strip's schedule (its allowance x i / count), wider; ahead, narrower; near it, as it was.
  double at(std::size_t i, std::size_t count);
  double tolerance() const;

 private:
  FramePace& frame_;
  const Clock::time_point start_;
  const double allowance_ms_;
  int step_;
  int widest_;
  std::size_t last_i_ = 0;
  double log_sum_ = 0, weight_ = 0;  // steps of the schedule passed at each tolerance, for the mean
};

class FramePace {
 public:
  using Clock = std::chrono::steady_clock;
  // A render that began at `start` with `strips` strips on `threads` threads aims at `budget_ms`
  // from `start`, beginning at `tolerance` px (the cost model's choice, snapped to the grid).
  FramePace(Clock::time_point start, double budget_ms, int strips, int threads, double tolerance);

  // The allowance of the next strip to begin, ms: the time left until the budget's end, shared by
  // the strips not yet begun and half of each one the other threads are sweeping, per thread.
  double next_allowance_ms();
  int start_step() const { return start_step_; }

  // After every strip ended: the widest tolerance any strip used, and the mean of log tolerance
  // over the schedule's steps passed (what the cost model learns from), px, on the grid.
  double widest_tolerance() const;
  double mean_tolerance() const;

 private:
  friend class StripPace;
  void report(int widest, double log_sum, double weight);

  const Clock::time_point start_;
  const double budget_ms_;
  const int strips_, threads_, start_step_;
  std::atomic<int> begun_{0};
  mutable std::mutex mutex_;
  int widest_;
  double log_sum_ = 0, weight_ = 0;
};

}  // namespace voxel
