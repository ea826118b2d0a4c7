// The time budget's cost model (voxel/render/budget.hpp): its choice is non-increasing in the
// budget for every state, its fit recovers a power law it is fed, and it follows real renders.
// Times are fed to the model, never asserted against the clock.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "test_terrain.hpp"
#include "voxel/render/budget.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;

namespace {

std::vector<double> budgets() {  // 0.01 ms .. 100 s, 2^(1/4) apart
  std::vector<double> b;
  for (double ms = 0.01; ms < 1e5; ms *= std::pow(2.0, 0.25)) b.push_back(ms);
  return b;
}

void expect_monotone(const CostModel& model, const char* state) {
  double last = INFINITY;
  for (double ms : budgets()) {
    const double t = model.choose(ms);
    EXPECT_LE(t, last) << state << ", budget " << ms << " ms";
    EXPECT_GE(t, kBudgetMinTolerance);
    EXPECT_LE(t, kBudgetMaxTolerance);
    last = t;
  }
}

}  // namespace

// Before any render: 1 px for every budget (nothing is known); after each observation, of any
// shape (falling, flat, rising with the tolerance: noise), still non-increasing.
TEST(ToleranceBudget, ABiggerBudgetNeverGetsALargerTolerance) {
  CostModel model;
  for (double ms : budgets()) EXPECT_EQ(model.choose(ms), 1.0);
  const double feed[][2] = {{1, 8}, {16, 2}, {4, 4}, {0.25, 20}, {64, 30}, {2, 1}, {2, 1}, {256, 0.1}};
  for (const auto& [t, ms] : feed) {
    model.observe(t, ms);
    expect_monotone(model, "after an observation");
  }
}

// Fed ms = 12 t^-0.5 at 1 and 16 px (as voxel render's probes), the model's choice for a budget
// of 12 t^-0.5 is t within a grid step (2^(1/8)) plus the prior's pull on the slope.
TEST(ToleranceBudget, TheFitRecoversAPowerLaw) {
  CostModel model;
  for (int round = 0; round < 6; ++round)
    for (double t : {1.0, 16.0}) model.observe(t, 12 / std::sqrt(t));
  for (double t : {1.0, 2.0, 4.0, 8.0, 16.0}) {
    const double chosen = model.choose(12 / std::sqrt(t));
    EXPECT_NEAR(std::log2(chosen), std::log2(t), 0.25) << t;
  }
  EXPECT_EQ(model.observations(), 12);
}

// Observations that are not a render (zero, negative, infinite) are ignored.
TEST(ToleranceBudget, ObservationsThatAreNoRenderAreIgnored) {
  CostModel model;
  model.observe(0, 5);
  model.observe(1, -1);
  model.observe(INFINITY, 5);
  model.observe(1, NAN);
  EXPECT_EQ(model.observations(), 0);
  EXPECT_EQ(model.choose(3), 1.0);
}

// Real renders of the hills (320 x 200): the tolerance chosen for a budget is monotone in it at
// every state the measured renders leave, and a large tolerance measurably costs fewer steps.
TEST(ToleranceBudget, FollowsRealRenders) {
  const auto terrain = test::hills_terrain();
  const Camera camera{
      .x = 100, .y = 180, .z = 110, .heading_deg = 30, .pitch_deg = -15, .width = 320, .height = 200, .distance = 900};
  CostModels models;
  CostModel& model = models.at(cost_model_key("hills", 320, 200, "balanced"));
  EXPECT_EQ(&model, &models.at(cost_model_key("hills", 320, 200, "balanced")));
  EXPECT_NE(&model, &models.at(cost_model_key("hills", 320, 201, "balanced")));
  Quality q = quality_preset("balanced");
  for (double budget : {0.5, 50.0, 2.0, 5.0, 0.2, 20.0}) {
    q.tolerance = model.choose(budget);
    model.observe(*q.tolerance, render(*terrain, camera, {}, q).stats.ms);
    expect_monotone(model, "after a render");
  }
  q.tolerance = kBudgetMinTolerance;
  const auto fine = render(*terrain, camera, {}, q).stats.depth_steps;
  q.tolerance = kBudgetMaxTolerance;
  EXPECT_LT(render(*terrain, camera, {}, q).stats.depth_steps, fine);
}

// Without a named preset the budget climbs the ladder: nothing rendered yet, `balanced` at 1 px;
// once `fast` has been measured (ms = 2 t^-0.4), a tiny budget takes `fast` at its coarsest, a
// huge one `high` (predicted through the ladder's cost priors) at its finest, and along growing
// budgets the choice never moves down the ladder nor, on one rung, to a larger tolerance.
TEST(ToleranceBudget, WithoutAPresetTheBudgetClimbsTheLadder) {
  CostModels models;
  const BudgetChoice none = choose_preset_and_tolerance(models, "d", 640, 360, 5);
  EXPECT_EQ(none.preset, "balanced");
  EXPECT_EQ(none.tolerance, 1.0);
  CostModel& fast = models.at(cost_model_key("d", 640, 360, "fast"));
  for (double t : {1.0, 16.0}) fast.observe(t, 2 * std::pow(t, -0.4));
  const std::vector<std::string> ladder = budget_ladder();
  ASSERT_EQ(ladder.front(), "high");
  ASSERT_EQ(ladder.back(), "fast");
  EXPECT_EQ(choose_preset_and_tolerance(models, "d", 640, 360, 1e-3).preset, "fast");
  EXPECT_EQ(choose_preset_and_tolerance(models, "d", 640, 360, 1e-3).tolerance, kBudgetMaxTolerance);
  EXPECT_EQ(choose_preset_and_tolerance(models, "d", 640, 360, 1e5).preset, "high");
  EXPECT_EQ(choose_preset_and_tolerance(models, "d", 640, 360, 1e5).tolerance, kBudgetMinTolerance);
  auto rung = [&](const std::string& p) { return std::find(ladder.begin(), ladder.end(), p) - ladder.begin(); };
  std::ptrdiff_t last_rung = ladder.size();
  double last_t = INFINITY;
  for (double ms : budgets()) {
    const BudgetChoice c = choose_preset_and_tolerance(models, "d", 640, 360, ms);
    ASSERT_LT(rung(c.preset), std::ptrdiff_t(ladder.size())) << c.preset;
    EXPECT_LE(rung(c.preset), last_rung) << ms << " ms";
    if (rung(c.preset) == last_rung) EXPECT_LE(c.tolerance, last_t) << ms << " ms";
    last_rung = rung(c.preset);
    last_t = c.tolerance;
  }
  // A model of another size or dataset is not this one's.
  EXPECT_EQ(choose_preset_and_tolerance(models, "d", 640, 361, 5).preset, "balanced");
  EXPECT_EQ(choose_preset_and_tolerance(models, "e", 640, 360, 5).preset, "balanced");
}

// A budget paces the sweep by the clock (RenderOptions::pace_ms, renderer/src/frame_pace.hpp):
// with no time at all (1 us) every check is behind and widens the tolerance, with a minute every
// check is ahead and narrows it (no render here takes seconds, even under the sanitizers), so the
// tiny budget sweeps fewer steps at a larger tolerance; what the render used is in its stats, on the
// budget's grid, and a render without a budget reports none.
TEST(ToleranceBudget, APacedRenderWidensWhenBehindAndNarrowsWhenAhead) {
  const auto terrain = test::hills_terrain();
  const Camera camera{
      .x = 100, .y = 180, .z = 110, .heading_deg = 30, .pitch_deg = -5, .width = 640, .height = 360, .distance = 900};
  const Quality q = quality_preset("balanced");  // no tolerance: a paced render starts at 1 px
  RenderOptions hurry, leisure;
  hurry.pace_ms = 1e-3;
  leisure.pace_ms = 60000;
  const RenderStats fast = render(*terrain, camera, {}, q, hurry).stats;
  const RenderStats slow = render(*terrain, camera, {}, q, leisure).stats;
  EXPECT_GT(fast.tolerance_widest, 1.0);
  EXPECT_GT(fast.tolerance_mean, 1.0);
  EXPECT_EQ(slow.tolerance_widest, 1.0);  // its start, narrowed from
  EXPECT_LT(slow.tolerance_mean, 1.0);
  EXPECT_LT(fast.depth_steps, slow.depth_steps);
  for (double t : {fast.tolerance_widest, fast.tolerance_mean, slow.tolerance_widest, slow.tolerance_mean}) {
    EXPECT_GE(t, kBudgetMinTolerance);
    EXPECT_LE(t, kBudgetMaxTolerance);
    EXPECT_DOUBLE_EQ(std::exp2(std::round(8 * std::log2(t)) / 8), t);
  }
  const RenderStats fixed = render(*terrain, camera, {}, q).stats;
  EXPECT_EQ(fixed.tolerance_widest, 0);
  EXPECT_EQ(fixed.tolerance_mean, 0);
}

// Two renders at near tolerances and far apart in time (the first of a size, cold, then a warm
// one: a paced render's mean tolerance follows its time) fit no slope steeper than kMinSlope, so
// they do not promise a second at the finest tolerance: a 1 s budget gets it.
TEST(ToleranceBudget, TwoNearRendersDoNotFitACliff) {
  CostModel model;
  model.observe(16, 14);
  model.observe(32, 0.23);
  EXPECT_EQ(model.choose(1000), kBudgetMinTolerance);
  EXPECT_LT(*model.predict(kBudgetMinTolerance), 1000);
}
