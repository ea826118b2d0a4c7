#include "cancel.hpp"

namespace voxel {

namespace {
thread_local const RenderOptions* t_options = nullptr;
}

bool stop_requested(const RenderOptions& options, bool& by_deadline) {
  if (options.deadline && std::chrono::steady_clock::now() >= *options.deadline) {
    by_deadline = true;
    return true;
  }
  if (options.cancelled && options.cancelled()) {
    by_deadline = false;
    return true;
  }
  return false;
}

void throw_if_cancelled() {
  bool by_deadline = false;
  if (t_options && stop_requested(*t_options, by_deadline)) throw RenderCancelled(by_deadline);
}

CancelScope::CancelScope(const RenderOptions* options) : previous_(t_options) { t_options = options; }
CancelScope::~CancelScope() { t_options = previous_; }

}  // namespace voxel
