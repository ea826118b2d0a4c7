#pragma once
// The time budget per view (issue 28): the views of one dataset and image size differ by about 4x
// in time at one tolerance (docs/accuracy.md, "Time budget"), more than the +- 25 % band, so a
// model of time against the tolerance alone misses the band whatever it fits. Here the time is
// a cost per unit of work (`WorkCostModel`, fitted from measured renders) and the work is the
// view's own, counted by probes: renders of the same view at 1/kProbeScale of its width and
// height with the tolerance scaled alike, which take the same depth steps in cells (the step test
// compares a height range against tolerance x depth / focal, and the focal scales with the width)
// over the same strips (eight of them at both sizes), so a probe's column steps x kProbeScale are
// the full render's. docs/camera.md, "A time budget", states the form.
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "voxel/render/render.hpp"

namespace voxel {

inline constexpr int kProbeScale = 16;
inline constexpr int kProbes = 3;  // at most, per budgeted render

// The work of a render: sample columns x depth steps that read terrain (culled steps read none).
double render_work(const RenderStats& stats);

// ms = c W (W = render_work): c is the median of ms / W over the last kWindow measured renders, so
// that a render slowed by other work on the machine (a spike of several times) moves it by one
// place, not by its size. Thread-safe.
class WorkCostModel {
 public:
  static constexpr std::size_t kWindow = 9;
  void observe(double work, double ms);
  int observations() const;
  // The work a render of `ms` can do; nothing before the first observation.
  std::optional<double> work_for(double ms) const;

 private:
  mutable std::mutex mutex_;
  std::deque<double> ratios_;  // ms / W, oldest first
  int count_ = 0;
};

// One model per key (cost_model_key), made on first use; references stay valid.
class WorkCostModels {
 public:
  WorkCostModel& at(const std::string& key);

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<WorkCostModel>> models_;
};

struct ViewProbe {
  double tolerance = 1;  // the tolerance for the budget, on the 2^(1/8) grid
  double ms = 0;         // the probes' own time
  // The full render's work as the probes predict it (0 without a probe): the model observes this
  // against the render's time, so that its ratio absorbs the probes' own bias (a probe's few
  // columns, the power law between two tolerances).
  double work = 0;
};

// The tolerance whose full render of this view, with the probes' own time, takes about budget_ms
// by `model`: a probe at `guess`, one 8x coarser or finer (towards the work the model gives the
// time left), then secant steps of a power law of work in the tolerance through the last two, up
// to kProbes probes in all; clamped to
// [kBudgetMinTolerance, kBudgetMaxTolerance] on the 2^(1/8) grid (equal choices, equal ETags).
ViewProbe tolerance_for_budget(const Terrain& terrain, const Camera& camera, const Scene& scene, const Quality& quality,
                               const RenderOptions& options, const WorkCostModel& model, double budget_ms,
                               double guess);

}  // namespace voxel
