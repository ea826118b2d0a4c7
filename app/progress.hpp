#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal (logs stay clean).
#include <chrono>

namespace voxel::flyover {

class ProgressBar {
 public:
  ProgressBar();
  bool active() const { return active_; }
  void update(int done, int total, int kept);
  void finish();

 private:
  bool active_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace voxel::flyover
