#pragma once
// Admission control for renders, by cost: renders run together while the sum of their costs stays
// within `max_cost` (a render costlier than that alone still runs when nothing else does), at most
// `max_waiting` wait (each for at most `max_wait`, or until its own deadline), and anything beyond
// is refused at once, so a full server answers 503 with Retry-After instead of queueing without
// bound. With cost 1 per render it is a plain limit on renders running at once.
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

namespace voxel::server {

class RenderGate {
 public:
  using Clock = std::chrono::steady_clock;
  RenderGate(double max_cost, int max_waiting, std::chrono::milliseconds max_wait);

  // Holds `cost` of the gate while alive.
  class Permit {
   public:
    Permit(RenderGate* gate, double cost) : gate_(gate), cost_(cost) {}
    ~Permit();
    Permit(const Permit&) = delete;
    Permit& operator=(const Permit&) = delete;

   private:
    RenderGate* gate_;
    double cost_;
  };

  // A permit, or null when the gate is full and its queue too, or the wait ran out (the caller
  // answers 503). `cost` >= 0; `give_up` shortens the wait (a request's deadline).
  std::unique_ptr<Permit> try_enter(double cost = 1, std::optional<Clock::time_point> give_up = {});
  int running() const;
  int waiting() const;
  double running_cost() const;

 private:
  void leave(double cost);
  bool fits(double cost) const { return running_ == 0 || cost_ + cost <= max_cost_ * (1 + 1e-9); }
  const double max_cost_;
  const int max_waiting_;
  const std::chrono::milliseconds max_wait_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  int running_ = 0, waiting_ = 0;
  double cost_ = 0;
};

}  // namespace voxel::server
