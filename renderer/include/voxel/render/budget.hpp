#pragma once
// The time budget (`budget_ms=N`, `--budget-ms N`): a cost model of the render time against the
// screen-space tolerance, kept per key (dataset, image size, preset) and updated from every
// measured render, picks the tolerance whose predicted time is the budget (docs/camera.md, "A time
// budget", states the form and its fit; docs/accuracy.md the measured hit rate).
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace voxel {

// The tolerances a budget may choose, pixels: from a sixteenth of a pixel (the preset's image on
// rough ground) to 256 (far steps everywhere), on a grid of 2^(1/8) so that equal choices give
// equal ETags.
inline constexpr double kBudgetMinTolerance = 1.0 / 16, kBudgetMaxTolerance = 256;

// log ms = a + s log t (a power law, s < 0), least squares over the observed (t, ms), each weighted
// by kDecay^age so that the latest renders (the cameras now asked for) count most, with the slope
// held towards kPriorSlope by a ridge of weight kPriorWeight: one observation moves a, two or more
// at different tolerances fit s. The prior is the steepest of the suite's tolerance curves from 1 to
// 32 px (docs/accuracy.md: about -0.2; most are flatter), so that one render does not promise a
// coarse tolerance a speed it cannot give. Thread-safe.
class CostModel {
 public:
  static constexpr double kDecay = 0.8, kPriorSlope = -0.2, kPriorWeight = 0.5, kMaxSlope = -0.05;
  // The steepest slope fitted: twice the steepest view's (8.5x from 256 to 1/16 px, docs/accuracy.md:
  // -0.26). A paced render's tolerance follows its time, so two renders at near tolerances, the first
  // of a size slowed by its cold start, would otherwise fit a slope that promises minutes at 1/16 px.
  static constexpr double kMinSlope = -0.5;

  // The tolerance for a render of at most about budget_ms (> 0): non-increasing in budget_ms for a
  // given state; with no observation yet 1 px.
  double choose(double budget_ms) const;
  // The fitted time of a render at `tolerance` px, ms; nothing before the first observation.
  std::optional<double> predict(double tolerance) const;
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
  // The model of `key` if one was made (nullptr otherwise): looking does not make one.
  const CostModel* find(const std::string& key);

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<CostModel>> models_;
};

// The key of a render's model: dataset, image size and preset ("hills|1280x720|balanced").
std::string cost_model_key(const std::string& dataset, int width, int height, const std::string& preset);

// A budget with no preset named: one tolerance range alone cannot span the times asked for (at
// 1280x720 `fast` at its finest takes about a third of `balanced`, `balanced` a sixth of `high`
// at its coarsest, docs/accuracy.md), so the budget picks the preset too. The ladder runs from the
// best preset to the cheapest; the first whose coarsest render (kBudgetMaxTolerance) is predicted
// within kLadderFit of the budget is taken, and its model picks the tolerance, unless even its
// finest render is under that while the better rung's coarsest is nearer the budget (in log
// time): then the better one. A preset not yet rendered at this key is predicted from the best
// one that was, through its cost prior (relative time at equal tolerance, budget.cpp); with none
// rendered, `balanced` at 1 px.
struct BudgetChoice {
  std::string preset;
  double tolerance = 1;
  // The model's time for that preset and tolerance, ms (X-Voxel-Predicted-Ms, so that a miss can be
  // told from the model's error); nothing before the first render of the key.
  std::optional<double> predicted_ms;
};
inline constexpr double kLadderFit = 0.85;  // the coarsest render within 85 % of the budget: room for the view's spread
// The ladder's presets, best first.
std::vector<std::string> budget_ladder();
BudgetChoice choose_preset_and_tolerance(CostModels& models, const std::string& dataset, int width, int height,
                                         double budget_ms);

}  // namespace voxel
