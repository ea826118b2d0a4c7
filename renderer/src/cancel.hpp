#pragma once
// Render cancellation inside the sweeps: render() installs its RenderOptions for the thread running
// a strip, and long loops (the reference march, per sample column) call throw_if_cancelled().
#include "voxel/render/render.hpp"

namespace voxel {

// True when `options` asks to stop now (callback or deadline); sets `by_deadline` accordingly.
bool stop_requested(const RenderOptions& options, bool& by_deadline);

// Throws RenderCancelled when the options installed on this thread ask to stop; else nothing.
void throw_if_cancelled();

// Installs `options` for this thread while alive (nested scopes restore the previous one).
class CancelScope {
 public:
  explicit CancelScope(const RenderOptions* options);
  ~CancelScope();
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

 private:
  const RenderOptions* previous_;
};

}  // namespace voxel
