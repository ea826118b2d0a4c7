#include "voxel/render/budget.hpp"

#include <algorithm>
#include <cmath>

namespace voxel {

double CostModel::choose(double budget_ms) const {
  std::lock_guard lock(mutex_);
  if (w_ <= 0) return 1.0;
  const double mx = x_ / w_, my = y_ / w_;
  const double sxx = std::max(0.0, xx_ - x_ * mx), sxy = xy_ - x_ * my;
  const double slope = std::min(kMaxSlope, (sxy + kPriorWeight * kPriorSlope) / (sxx + kPriorWeight));
  const double log_t = mx + (std::log(budget_ms) - my) / slope;  // slope < 0: more time, a smaller t
  // On the 2^(1/8) grid; rounding is monotone, so the choice stays non-increasing in the budget.
  const double steps = std::round(8 * log_t / std::log(2.0));
  return std::clamp(std::exp2(steps / 8), kBudgetMinTolerance, kBudgetMaxTolerance);
}

void CostModel::observe(double tolerance, double ms) {
  if (!(tolerance > 0) || !(ms > 0) || !std::isfinite(tolerance) || !std::isfinite(ms)) return;
  const double x = std::log(tolerance), y = std::log(ms);
  std::lock_guard lock(mutex_);
  w_ = w_ * kDecay + 1;
  x_ = x_ * kDecay + x;
  y_ = y_ * kDecay + y;
  xx_ = xx_ * kDecay + x * x;
  xy_ = xy_ * kDecay + x * y;
  ++count_;
}

int CostModel::observations() const {
  std::lock_guard lock(mutex_);
  return count_;
}

CostModel& CostModels::at(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto& m = models_[key];
  if (!m) m = std::make_unique<CostModel>();
  return *m;
}

std::string cost_model_key(const std::string& dataset, int width, int height, const std::string& preset) {
  return dataset + "|" + std::to_string(width) + "x" + std::to_string(height) + "|" + preset;
}

}  // namespace voxel
