#pragma once
// Admission control for renders: at most `max_running` at once and at most `max_waiting` waiting
// (each for at most `max_wait`); anything beyond is refused at once, so a full server answers 503
// with Retry-After instead of queueing without bound.
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>

namespace voxel::server {

class RenderGate {
 public:
  RenderGate(int max_running, int max_waiting, std::chrono::milliseconds max_wait);

  // Holds one render slot while alive.
  class Permit {
   public:
    explicit Permit(RenderGate* gate) : gate_(gate) {}
    ~Permit();
    Permit(const Permit&) = delete;
    Permit& operator=(const Permit&) = delete;
   private:
    RenderGate* gate_;
  };

  // A permit, or null when the server is full (the caller answers 503).
  std::unique_ptr<Permit> try_enter();
  int running() const;
  int waiting() const;

 private:
  void leave();
  const int max_running_, max_waiting_;
  const std::chrono::milliseconds max_wait_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  int running_ = 0, waiting_ = 0;
};

}  // namespace voxel::server
