// The budget per view (voxel/render/budget_view.hpp): the cost per unit of work shrugs off a slow
// render, and the probes find for each view the tolerance whose full render does the work asked
// for. Work is counted (render_work), never timed: the counts are the same on any machine.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_terrain.hpp"
#include "voxel/render/budget.hpp"
#include "voxel/render/budget_view.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;

// ms / work of 1e-5 over a window, then one render 20x slower (a loaded machine): the work a
// budget buys moves by less than 1 %. Before any render nothing is known; non-renders are ignored.
TEST(BudgetPerView, TheCostPerWorkIsAMedian) {
  WorkCostModel model;
  EXPECT_FALSE(model.work_for(5));
  model.observe(0, 1);
  model.observe(1e5, NAN);
  EXPECT_EQ(model.observations(), 0);
  for (int i = 0; i < 8; ++i) model.observe(1e5 * (1 + i % 3), 1e-5 * 1e5 * (1 + i % 3) * (1 + 0.01 * i));
  const double before = *model.work_for(5);
  EXPECT_NEAR(before, 5 / 1e-5, 0.05 * 5 / 1e-5);
  model.observe(1e5, 20 * 1e-5 * 1e5);
  EXPECT_NEAR(*model.work_for(5), before, 0.01 * before);
  EXPECT_EQ(*model.work_for(-1), 0);
}

namespace {

double full_work(const Terrain& terrain, const Camera& camera, Quality q, double tolerance) {
  q.tolerance = tolerance;
  return render_work(render(terrain, camera, {}, q).stats);
}

}  // namespace

// Sixteen views of the hills (positions, headings, pitches and heights apart; 640x360, `fast` and
// `balanced`), each asked for the work halfway (in log) between its renders at 1 and 64 px, from a
// guess of 8 px, with "time" = 1e-3 x the full render's work fed back as the server does (the
// probes' predicted work against it). After the first three (the model's fit), the full render
// is within +- 25 % of the work asked on at least 80 % of the views, more than one tolerance for
// all (the median view's) gives. Measured: budget_view_test's output.
TEST(BudgetPerView, ProbesFindEachViewsTolerance) {
  const auto terrain = test::hills_terrain();
  for (const char* preset : {"fast", "balanced"}) {
    const Quality q = quality_preset(preset);
    int hits = 0, shared_hits = 0, views = 0;
    std::vector<double> targets;
    std::vector<Camera> cameras;
    for (int v = 0; v < 16; ++v) {
      Camera c{.x = 20.0 + 37 * v,
               .y = 200.0 - 23 * v,
               .z = 60.0 + 17 * (v % 5),
               .heading_deg = 23.0 * v,
               .pitch_deg = -5.0 - 2 * (v % 7),
               .width = 640,
               .height = 360,
               .distance = 600};
      cameras.push_back(c);
      targets.push_back(std::sqrt(full_work(*terrain, c, q, 1) * full_work(*terrain, c, q, 64)));
    }
    std::vector<double> sorted = targets;
    std::nth_element(sorted.begin(), sorted.begin() + 8, sorted.end());
    const double shared_target = sorted[8];
    WorkCostModel model;
    const double ms_per_work = 1e-3;  // a budget of seconds: the probes' own milliseconds do not move it
    model.observe(1e6, ms_per_work * 1e6);
    for (std::size_t v = 0; v < cameras.size(); ++v) {
      const ViewProbe p = tolerance_for_budget(*terrain, cameras[v], {}, q, {}, model, targets[v] * ms_per_work, 8);
      const double w = full_work(*terrain, cameras[v], q, p.tolerance);
      model.observe(p.work, ms_per_work * w);
      EXPECT_GE(p.tolerance, kBudgetMinTolerance);
      EXPECT_LE(p.tolerance, kBudgetMaxTolerance);
      std::printf("  %s view %zu: target %.0f, chosen %.3g px, work %.0f (probes %.0f)\n", preset, v, targets[v],
                  p.tolerance, w, p.work);
      if (v < 3) continue;
      hits += std::abs(w / targets[v] - 1) <= 0.25;
      shared_hits += std::abs(shared_target / targets[v] - 1) <= 0.25;
      ++views;
    }
    std::printf("%s: probes %d / %d within 25 %% of the work asked, one tolerance for all %d / %d\n", preset, hits,
                views, shared_hits, views);
    EXPECT_GE(hits, 0.8 * views) << preset;
    EXPECT_LT(shared_hits, hits) << preset;
  }
}
