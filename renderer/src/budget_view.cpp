#include "voxel/render/budget_view.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "voxel/render/budget.hpp"

namespace voxel {

double render_work(const RenderStats& stats) {
  if (stats.depth_steps == 0) return 0;
  const double drawn = 1 - double(stats.culled_steps) / double(stats.depth_steps);
  return double(stats.column_steps) * drawn;
}

void WorkCostModel::observe(double work, double ms) {
  if (!(work > 0) || !(ms > 0) || !std::isfinite(work) || !std::isfinite(ms)) return;
  std::lock_guard lock(mutex_);
  ratios_.push_back(ms / work);
  if (ratios_.size() > kWindow) ratios_.pop_front();
  ++count_;
}

int WorkCostModel::observations() const {
  std::lock_guard lock(mutex_);
  return count_;
}

std::optional<double> WorkCostModel::work_for(double ms) const {
  std::lock_guard lock(mutex_);
  if (ratios_.empty()) return std::nullopt;
  std::vector<double> r(ratios_.begin(), ratios_.end());
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return std::max(0.0, ms) / r[r.size() / 2];
}

WorkCostModel& WorkCostModels::at(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto& m = models_[key];
  if (!m) m = std::make_unique<WorkCostModel>();
  return *m;
}

namespace {

double on_grid(double t) {
  return std::clamp(std::exp2(std::round(8 * std::log2(t)) / 8), kBudgetMinTolerance, kBudgetMaxTolerance);
}

struct Probe {
  double work, ms;
};

Probe probe(const Terrain& terrain, const Camera& camera, const Scene& scene, Quality quality,
            const RenderOptions& options, double tolerance) {
  Camera small = camera;
  small.width = std::max(1, camera.width / kProbeScale);
  small.height = std::max(1, camera.height / kProbeScale);
  quality.tolerance = tolerance / kProbeScale;  // the same height limit per depth: focal / kProbeScale
  quality.lod_bias -= std::log2(double(camera.width) / small.width);  // the same levels at each depth
  RenderOptions o = options;
  o.want_depth = false;
  const RenderStats s = render(terrain, small, scene, quality, o).stats;
  return {render_work(s) * camera.width / small.width, s.ms};
}

}  // namespace

ViewProbe tolerance_for_budget(const Terrain& terrain, const Camera& camera, const Scene& scene, const Quality& quality,
                               const RenderOptions& options, const WorkCostModel& model, double budget_ms,
                               double guess) {
  guess = on_grid(guess);
  Probe a = probe(terrain, camera, scene, quality, options, guess);
  double ms = a.ms;
  // The time left for the render: the budget less the probes (about as long each).
  const double work_target = model.work_for(budget_ms - kProbes * a.ms).value_or(0);
  if (!(a.work > 0) || !(work_target > 0)) return {guess, ms, a.work};  // nothing drawn: nothing to steer by
  double ta = guess, tb = on_grid(a.work > work_target ? guess * 8 : guess / 8);
  if (tb == ta) return {ta, ms, a.work};
  Probe b = probe(terrain, camera, scene, quality, options, tb);
  ms += b.ms;
  // Secant steps in (log t, log W): W = W_a (t / t_a)^s through the last two probes; the work
  // does not grow with the tolerance, and where it is flat (s >= 0) the end nearer the target.
  auto nearer = [&](double t1, double w1, double t2, double w2) {
    const bool second = w2 > 0 && std::abs(std::log(w2 / work_target)) < std::abs(std::log(w1 / work_target));
    return second ? ViewProbe{t2, ms, w2} : ViewProbe{t1, ms, w1};
  };
  for (int k = 2;; ++k) {
    const double s = b.work > 0 ? std::log(b.work / a.work) / std::log(tb / ta) : 0;
    if (!(s < -1e-3)) return nearer(ta, a.work, tb, b.work);
    const double t = on_grid(ta * std::exp(std::log(work_target / a.work) / s));
    if (k == kProbes || t == ta || t == tb) return {t, ms, a.work * std::pow(t / ta, s)};
    const Probe c = probe(terrain, camera, scene, quality, options, t);
    ms += c.ms;
    // Keep the probe nearest the target and the new one.
    if (std::abs(std::log(a.work / work_target)) > std::abs(std::log(b.work / work_target))) a = b, ta = tb;
    b = c, tb = t;
  }
}

}  // namespace voxel
