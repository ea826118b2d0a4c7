// Bounded admission of renders (see render_gate.hpp).
#include "render_gate.hpp"

namespace voxel::server {

RenderGate::RenderGate(int max_running, int max_waiting, std::chrono::milliseconds max_wait)
    : max_running_(max_running), max_waiting_(max_waiting), max_wait_(max_wait) {}

RenderGate::Permit::~Permit() { gate_->leave(); }

std::unique_ptr<RenderGate::Permit> RenderGate::try_enter() {
  std::unique_lock lock(mutex_);
  if (running_ < max_running_) {
    ++running_;
    return std::make_unique<Permit>(this);
  }
  if (waiting_ >= max_waiting_ || max_wait_.count() == 0) return nullptr;
  ++waiting_;
  bool got = freed_.wait_for(lock, max_wait_, [&] { return running_ < max_running_; });
  --waiting_;
  if (!got) return nullptr;
  ++running_;
  return std::make_unique<Permit>(this);
}

void RenderGate::leave() {
  {
    std::lock_guard lock(mutex_);
    --running_;
  }
  freed_.notify_one();
}

int RenderGate::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

int RenderGate::waiting() const {
  std::lock_guard lock(mutex_);
  return waiting_;
}

}  // namespace voxel::server
