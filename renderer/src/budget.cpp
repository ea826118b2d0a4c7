#include "voxel/render/budget.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace voxel {

namespace {

struct Fit {
  double mx, my, slope;  // log ms = my + slope (log t - mx)
};

Fit fit(double w, double x, double y, double xx, double xy) {
  const double mx = x / w, my = y / w;
  const double sxx = std::max(0.0, xx - x * mx), sxy = xy - x * my;
  return {mx, my,
          std::clamp((sxy + CostModel::kPriorWeight * CostModel::kPriorSlope) / (sxx + CostModel::kPriorWeight),
                     CostModel::kMinSlope, CostModel::kMaxSlope)};
}

}  // namespace

std::optional<double> CostModel::predict(double tolerance) const {
  std::lock_guard lock(mutex_);
  if (w_ <= 0) return std::nullopt;
  const Fit f = fit(w_, x_, y_, xx_, xy_);
  return std::exp(f.my + f.slope * (std::log(tolerance) - f.mx));
}

double CostModel::choose(double budget_ms) const {
  std::lock_guard lock(mutex_);
  if (w_ <= 0) return 1.0;
  const Fit f = fit(w_, x_, y_, xx_, xy_);
  const double log_t = f.mx + (std::log(budget_ms) - f.my) / f.slope;  // slope < 0: more time, a smaller t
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

const CostModel* CostModels::find(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto it = models_.find(key);
  return it == models_.end() ? nullptr : it->second.get();
}

std::string cost_model_key(const std::string& dataset, int width, int height, const std::string& preset) {
  return dataset + "|" + std::to_string(width) + "x" + std::to_string(height) + "|" + preset;
}

namespace {

struct Rung {
  const char* preset;
  double cost;  // relative time at equal tolerance (1280x720, docs/accuracy.md's presets table)
};
constexpr Rung kLadder[] = {{"high", 20}, {"balanced", 3}, {"fast", 1}};  // best first

}  // namespace

std::vector<std::string> budget_ladder() {
  std::vector<std::string> names;
  for (const Rung& r : kLadder) names.emplace_back(r.preset);
  return names;
}

BudgetChoice choose_preset_and_tolerance(CostModels& models, const std::string& dataset, int width, int height,
                                         double budget_ms) {
  // A rendered rung to predict the others from: the first with observations.
  const CostModel* known = nullptr;
  double known_cost = 1;
  for (const Rung& r : kLadder)
    if (const CostModel* m = models.find(cost_model_key(dataset, width, height, r.preset)); m && m->observations()) {
      known = m;
      known_cost = r.cost;
      break;
    }
  if (!known) return {"balanced", 1.0};
  struct Range {
    const CostModel* model;
    double scale;  // an unrendered rung: the known one's curve, scaled by the priors
    double coarsest, finest;
    BudgetChoice at(const char* preset, double budget) const {
      const double t = model->choose(budget / scale);
      return {preset, t, *model->predict(t) * scale};
    }
  };
  auto range = [&](const Rung& r) {
    const CostModel* m = models.find(cost_model_key(dataset, width, height, r.preset));
    const bool observed = m && m->observations() > 0;
    Range g{observed ? m : known, observed ? 1 : r.cost / known_cost, 0, 0};
    g.coarsest = *g.model->predict(kBudgetMaxTolerance) * g.scale;
    g.finest = *g.model->predict(kBudgetMinTolerance) * g.scale;
    return g;
  };
  for (std::size_t i = 0; i < std::size(kLadder); ++i) {
    const Range g = range(kLadder[i]);
    const bool last = i + 1 == std::size(kLadder);
    if (!last && g.coarsest > kLadderFit * budget_ms) continue;  // too slow even at its coarsest
    // This rung fits. If even its finest is well under the budget, the better rung (too slow at its
    // coarsest) may come closer: the nearer of the two in log time.
    if (i > 0 && g.finest < kLadderFit * budget_ms) {
      const Range better = range(kLadder[i - 1]);
      if (std::log(better.coarsest / budget_ms) < std::log(budget_ms / g.finest))
        return better.at(kLadder[i - 1].preset, budget_ms);
    }
    return g.at(kLadder[i].preset, budget_ms);
  }
  return {"fast", kBudgetMaxTolerance};  // not reached: the last rung always returns
}

}  // namespace voxel
