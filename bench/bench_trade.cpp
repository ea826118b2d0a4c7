#include "bench_trade.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <random>

#include "voxel/core/hash.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/quality_json.hpp"

namespace voxel::bench {

namespace {

// The curve's schedule: a step of max(step_min, 0.01 d), finer than fast's (docs/accuracy.md).
constexpr double kCurveStepGrowth = 0.01;

// Everything that changes the image; equal keys are measured once per view.
std::string knob_key(const Quality& q) {
  nlohmann::json j = quality_json(q);
  j.erase("name");
  return j.dump();
}

struct Measured {
  double ms = 0, ms_large = -1;
  std::uint64_t depth_steps = 0;
  ImageError error;
  std::string image;  // hash of the pixels
};

}  // namespace

Quality classic_sweep() {
  Quality q;
  q.name = "classic";
  q.sampling = Sampling::nearest;
  q.step_min = 1.0;
  q.step_growth = 0;
  q.step_increment = 0.005;
  q.span_interpolation = false;
  q.lod_bias = -1e9;  // level 0 only: the classic loop reads one map
  return q;
}

Quality tolerance_base() {
  // Nearest samples of level_for_depth's level (lod bias 0) with blended spans: the spans blend
  // the skipped ground's colours where flat spans would repeat one (measured against fast's flat
  // spans on a finer schedule in docs/accuracy.md: lower MAE in fewer steps on every view).
  Quality q = quality_preset("fast");
  q.name = "tolerance";
  q.step_growth = kCurveStepGrowth;
  q.lod_bias = 0;
  q.span_interpolation = true;
  q.span_shift = 0;
  return q;
}

Quality tolerance_flat_base() {
  // fast's sampling and span writer (nearest reads of its level, flat spans projected a quarter
  // step on): at fast's cost per column step, so that its time is reached by skipping steps.
  Quality q = quality_preset("fast");
  q.name = "tolerance-flat";
  q.step_growth = kCurveStepGrowth;
  return q;
}

std::vector<CurveBase> curve_bases() { return {{"flat", tolerance_flat_base()}, {"blended", tolerance_base()}}; }

std::vector<double> curve_tolerances() { return {0.5, 1, 2, 4, 8, 16, 32, 64}; }

std::vector<Variant> trade_variants() {
  std::vector<Variant> v;
  for (const char* p : {"fast", "balanced", "high"}) v.push_back({"preset", p, quality_preset(p)});
  v.push_back({"classic", "classic", classic_sweep()});
  const Quality base = quality_preset("balanced");
  auto sweep = [&](const std::string& family, const std::string& value, auto set) {
    Quality q = base;
    set(q);
    q.name = family + "=" + value;
    v.push_back({family, q.name, q});
  };
  for (double g : {0.003, 0.006, 0.01, 0.015, 0.025, 0.04})
    sweep("step_growth", number_text(g), [g](Quality& q) { q.step_growth = g; });
  for (double m : {0.25, 0.5, 1.0, 2.0}) sweep("step_min", number_text(m), [m](Quality& q) { q.step_min = m; });
  sweep("sampling", "nearest", [](Quality& q) { q.sampling = Sampling::nearest; });
  sweep("sampling", "bilinear", [](Quality& q) { q.sampling = Sampling::bilinear; });
  for (int n : {1, 2, 3}) sweep("supersample", std::to_string(n), [n](Quality& q) { q.supersample = n; });
  for (double b : {-1e9, -2.0, -1.0, -0.5, 0.0, 1.0})
    sweep("lod_bias", b < -1e6 ? "level0" : number_text(b), [b](Quality& q) { q.lod_bias = b; });
  sweep("span_interpolation", "off", [](Quality& q) { q.span_interpolation = false; });
  sweep("span_interpolation", "on", [](Quality& q) { q.span_interpolation = true; });
  return v;
}

void mark_pareto(nlohmann::json& variants) {
  for (auto& a : variants) {
    bool dominated = false;
    for (const auto& b : variants) {
      const double am = a["ms"], ae = a["mae"], bm = b["ms"], be = b["mae"];
      if (a.contains("image") && b.contains("image") && a["image"] == b["image"]) continue;
      if (bm <= am && be <= ae && (bm < am || be < ae)) {
        dominated = true;
        break;
      }
    }
    a["pareto"] = !dominated;
  }
}

// Times every distinct variant in rounds (each round renders each variant once), so a burst of
// load from other processes on the shared machine spreads over all variants instead of falling
// on one; returns the median per variant.
std::vector<double> round_robin_ms(const SceneView& view, const Camera& cam, const std::vector<const Quality*>& qs,
                                   int rounds) {
  std::vector<std::vector<double>> ms(qs.size());
  for (const Quality* q : qs) render(*view.terrain, cam, view.scene, *q);  // warm-up
  // Each round in its own (seeded, repeatable) order, so no variant always follows the same one.
  std::vector<std::size_t> order(qs.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 shuffle_rng(20261213);
  for (int r = 0; r < rounds; ++r) {
    std::shuffle(order.begin(), order.end(), shuffle_rng);
    for (std::size_t k : order) ms[k].push_back(render(*view.terrain, cam, view.scene, *qs[k]).stats.ms);
  }
  std::vector<double> medians;
  for (const auto& m : ms) medians.push_back(median(m));
  return medians;
}

nlohmann::json run_trade(const std::vector<SceneView>& views, const TradeSizes& sizes, bool knobs) {
  std::vector<Variant> variants = trade_variants();
  if (!knobs)  // the presets and classic only
    std::erase_if(variants, [](const Variant& v) { return v.family != "preset" && v.family != "classic"; });
  nlohmann::json out = {
      {"sizes", {{"error", {sizes.error_w, sizes.error_h}}, {"large", {sizes.large_w, sizes.large_h}}}},
      {"reps", sizes.reps},
      {"timing", "median over rounds; each round renders every distinct variant once"},
      {"depth_reference", "reference with 1 sample per pixel (exact depth at the pixel centre)"},
      {"views", nlohmann::json::array()}};
  RenderOptions with_depth;
  with_depth.want_depth = true;
  Quality depth_quality = quality_preset("reference");
  depth_quality.supersample = 1;
  for (const SceneView& view : views) {
    Camera cam = view.camera;
    cam.width = sizes.error_w;
    cam.height = sizes.error_h;
    Camera cam_large = cam;
    cam_large.width = sizes.large_w;
    cam_large.height = sizes.large_h;
    progress("trade: " + view.title + ": reference");
    const RenderOutput ref = render(*view.terrain, cam, view.scene, quality_preset("reference"), with_depth);
    const RenderOutput ref_depth = render(*view.terrain, cam, view.scene, depth_quality, with_depth);
    // Distinct knob sets: sweeps share balanced's own value with it.
    std::map<std::string, std::size_t> index;
    std::vector<const Quality*> distinct, presets;
    std::vector<std::size_t> slot(variants.size());
    for (std::size_t k = 0; k < variants.size(); ++k) {
      auto [it, fresh] = index.emplace(knob_key(variants[k].quality), distinct.size());
      if (fresh) distinct.push_back(&variants[k].quality);
      slot[k] = it->second;
      if (variants[k].family == "preset" || variants[k].family == "classic") presets.push_back(&variants[k].quality);
    }
    std::vector<Quality> curve;  // the tolerance sweeps, timed with the variants
    std::vector<std::string> curve_spans;
    for (const CurveBase& base : curve_bases())
      for (double px : curve_tolerances()) {
        curve.push_back(base.quality);
        curve.back().tolerance = px;
        curve_spans.push_back(base.spans);
      }
    std::vector<std::size_t> curve_slot;
    for (const Quality& q : curve) {
      auto [it, fresh] = index.emplace(knob_key(q), distinct.size());
      if (fresh) distinct.push_back(&q);
      curve_slot.push_back(it->second);
    }
    std::vector<Measured> m(distinct.size());
    for (std::size_t k = 0; k < distinct.size(); ++k) {
      const RenderOutput out = render(*view.terrain, cam, view.scene, *distinct[k], with_depth);
      m[k].error = compare(out, ref, ref_depth);
      m[k].image = std::to_string(fnv1a(out.image.rgb.data(), out.image.rgb.size()));
    }
    const std::vector<double> ms = round_robin_ms(view, cam, distinct, sizes.reps);
    for (std::size_t k = 0; k < distinct.size(); ++k) {
      m[k].ms = ms[k];
      m[k].depth_steps = render(*view.terrain, cam, view.scene, *distinct[k]).stats.depth_steps;
    }
    const std::vector<double> ms_large =
        knobs ? round_robin_ms(view, cam_large, presets, std::max(3, sizes.reps / 2)) : std::vector<double>();
    nlohmann::json rows = nlohmann::json::array();
    std::size_t preset_k = 0;
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const Variant& v = variants[k];
      const Measured& mk = m[slot[k]];
      nlohmann::json row = {{"family", v.family},
                            {"label", v.label},
                            {"knobs", quality_json(v.quality)},
                            {"ms", mk.ms},
                            {"depth_steps", mk.depth_steps},
                            {"mae", mk.error.mae},
                            {"psnr", mk.error.psnr},
                            {"depth_off_share", mk.error.depth_off_share},
                            {"image", mk.image}};
      if (knobs && (v.family == "preset" || v.family == "classic")) row["ms_large"] = ms_large[preset_k++];
      rows.push_back(row);
    }
    rows.push_back({{"family", "reference"},
                    {"label", "reference"},
                    {"knobs", quality_json(quality_preset("reference"))},
                    {"ms", ref.stats.ms},
                    {"depth_steps", ref.stats.depth_steps},
                    {"mae", 0.0},
                    {"psnr", 99.0},
                    {"depth_off_share", compare(ref, ref, ref_depth).depth_off_share}});
    mark_pareto(rows);
    nlohmann::json curve_rows = nlohmann::json::array();
    for (std::size_t k = 0; k < curve.size(); ++k) {
      const Measured& mk = m[curve_slot[k]];
      curve_rows.push_back({{"tolerance", *curve[k].tolerance},
                            {"spans", curve_spans[k]},
                            {"ms", mk.ms},
                            {"mae", mk.error.mae},
                            {"psnr", mk.error.psnr},
                            {"depth_steps", mk.depth_steps}});
    }
    nlohmann::json bases = nlohmann::json::array();
    for (const CurveBase& base : curve_bases())
      bases.push_back({{"spans", base.spans}, {"knobs", quality_json(base.quality)}});
    progress("trade: " + view.title + ": " + std::to_string(distinct.size()) + " distinct variants measured");
    out["views"].push_back({{"id", view.id},
                            {"title", view.title},
                            {"terrain", view.terrain->info().name},
                            {"camera", camera_json(cam)},
                            {"reference", {{"ms", ref.stats.ms}, {"depth_steps", ref.stats.depth_steps}}},
                            {"variants", rows},
                            {"curve", curve_rows},
                            {"curve_knobs", quality_json(tolerance_base())},
                            {"curve_bases", bases}});
  }
  return out;
}

}  // namespace voxel::bench
