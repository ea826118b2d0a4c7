#pragma once
// The time budget (`budget_ms=N`, `--budget-ms N`): a cost model of the render time against the
// screen-space tolerance, kept per key (dataset, image size, preset) and updated from every
// measured render, picks the tolerance whose predicted time is the budget (docs/camera.md, "A time
// budget", states the form and its fit; docs/accuracy.md the measured hit rate).
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace voxel {

// The tolerances a budget may choose, pixels: from a sixteenth of a pixel (the preset's image on
// rough ground) to 256 (far steps everywhere), on a grid of 2^(1/8) so that equal choices give
// equal ETags.
inline constexpr double kBudgetMinTolerance = 1.0 / 16, kBudgetMaxTolerance = 256;

// log ms = a + s log t (a power law, s < 0), least squares over the observed (t, ms), each weighted
// by kDecay^age so that the latest renders (the cameras now asked for) count most, with the slope
// held towards kPriorSlope by a ridge of weight kPriorWeight: one observation moves a, two or more
// at different tolerances fit s. Thread-safe.
class CostModel {
 public:
  static constexpr double kDecay = 0.8, kPriorSlope = -0.4, kPriorWeight = 0.5, kMaxSlope = -0.05;

  // The tolerance for a render of at most about budget_ms (> 0): non-increasing in budget_ms for a
  // given state; with no observation yet 1 px.
  double choose(double budget_ms) const;
  // A render at `tolerance` px took `ms`.
  void observe(double tolerance, double ms);
  int observations() const;

 private:
  mutable std::mutex mutex_;
  double w_ = 0, x_ = 0, y_ = 0, xx_ = 0, xy_ = 0;  // decayed sums of w, w x, w y, w x^2, w x y
  int count_ = 0;
};

// One model per key, made on first use; references stay valid for the owner's lifetime.
class CostModels {
 public:
  CostModel& at(const std::string& key);

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<CostModel>> models_;
};

// The key of a render's model: dataset, image size and preset ("hills|1280x720|balanced").
std::string cost_model_key(const std::string& dataset, int width, int height, const std::string& preset);

}  // namespace voxel
