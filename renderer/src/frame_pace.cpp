#include "frame_pace.hpp"

#include <algorithm>
#include <cmath>

namespace voxel {

namespace {

// The cost model's slope (voxel/render/budget.hpp: ms ~ t^s, s about -0.2): a time off by a factor r
// wants the tolerance moved by r^(1/|s|), i.e. 8 / |s| log2 r grid steps; at most kMaxMove steps
// (a factor 4) per check, so that one noisy reading does not throw the rest of the strip away.
constexpr double kStepsPerDoubling = 8 / 0.2;
constexpr int kMaxMove = 16;
// No move between 10 % ahead and 20 % behind the schedule (the clock's and the schedule's own
// noise): the schedule's steps near the camera draw the most rows, so an early reading leans behind.
constexpr double kAhead = 0.9, kBehind = 1.2;
// Before 5 % of the schedule the reading is mostly the strip's set-up: no move.
constexpr double kMinProgress = 0.05;

double tolerance_of(int step) { return std::exp2(step / 8.0); }

}  // namespace

StripPace::StripPace(FramePace& frame, double allowance_ms, int step)
    : frame_(frame), start_(Clock::now()), allowance_ms_(allowance_ms), step_(step), widest_(step) {}

StripPace::~StripPace() { frame_.report(widest_, log_sum_, weight_); }

double StripPace::tolerance() const { return tolerance_of(step_); }

double StripPace::at(std::size_t i, std::size_t count) {
  log_sum_ += double(i - last_i_) * step_;
  weight_ += double(i - last_i_);
  last_i_ = i;
  const double progress = count ? double(i) / double(count) : 1;
  if (progress < kMinProgress) return tolerance();
  const double elapsed = std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  const double planned = allowance_ms_ * progress;
  // > 1: behind (no time left: as far behind as can be); clamped so that the log is finite
  const double ratio = std::clamp(planned > 0 ? elapsed / planned : 1e6, 1e-6, 1e6);
  if (ratio < kAhead || ratio > kBehind) {
    const int move = int(std::lround(kStepsPerDoubling * std::log2(ratio)));
    step_ = std::clamp(step_ + std::clamp(move, -kMaxMove, kMaxMove), kMinStep, kMaxStep);
    widest_ = std::max(widest_, step_);
  }
  return tolerance();
}

FramePace::FramePace(Clock::time_point start, double budget_ms, int strips, int threads, double tolerance)
    : start_(start),
      budget_ms_(budget_ms),
      strips_(std::max(1, strips)),
      threads_(std::clamp(threads, 1, std::max(1, strips))),
      start_step_(std::clamp(int(std::lround(8 * std::log2(std::max(tolerance, 1e-300)))), StripPace::kMinStep,
                             StripPace::kMaxStep)),
      widest_(start_step_) {}

double FramePace::next_allowance_ms() {
  const int begun = begun_.fetch_add(1);
  const double left_ms = budget_ms_ - std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  const double share = std::max(1.0, (strips_ - begun + 0.5 * (threads_ - 1)) / threads_);
  return std::max(0.0, left_ms) / share;
}

void FramePace::report(int widest, double log_sum, double weight) {
  std::lock_guard lock(mutex_);
  widest_ = std::max(widest_, widest);
  log_sum_ += log_sum;
  weight_ += weight;
}

double FramePace::widest_tolerance() const {
  std::lock_guard lock(mutex_);
  return tolerance_of(widest_);
}

double FramePace::mean_tolerance() const {
  std::lock_guard lock(mutex_);
  return weight_ > 0 ? tolerance_of(int(std::lround(log_sum_ / weight_))) : tolerance_of(start_step_);
}

}  // namespace voxel
