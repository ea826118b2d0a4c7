// Bounded admission of renders by cost (see render_gate.hpp).
#include "render_gate.hpp"

namespace voxel::server {

RenderGate::RenderGate(double max_cost, int max_waiting, std::chrono::milliseconds max_wait)
    : max_cost_(max_cost), max_waiting_(max_waiting), max_wait_(max_wait) {}

RenderGate::Permit::~Permit() { gate_->leave(cost_); }

std::unique_ptr<RenderGate::Permit> RenderGate::try_enter(double cost, std::optional<Clock::time_point> give_up) {
  std::unique_lock lock(mutex_);
  if (fits(cost)) {
    ++running_;
    cost_ += cost;
    return std::make_unique<Permit>(this, cost);
  }
  if (waiting_ >= max_waiting_ || max_wait_.count() == 0) return nullptr;
  auto until = Clock::now() + max_wait_;
  if (give_up && *give_up < until) until = *give_up;
  ++waiting_;
  bool got = freed_.wait_until(lock, until, [&] { return fits(cost); });
  --waiting_;
  if (!got) return nullptr;
  ++running_;
  cost_ += cost;
  return std::make_unique<Permit>(this, cost);
}

void RenderGate::leave(double cost) {
  {
    std::lock_guard lock(mutex_);
    --running_;
    cost_ -= cost;
    if (running_ == 0) cost_ = 0;  // no drift from rounding
  }
  freed_.notify_all();  // several small renders may fit where one big one left
}

int RenderGate::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

int RenderGate::waiting() const {
  std::lock_guard lock(mutex_);
  return waiting_;
}

double RenderGate::running_cost() const {
  std::lock_guard lock(mutex_);
  return cost_;
}

}  // namespace voxel::server
