#include "bench_trade.hpp"

#include <map>
#include <sstream>

namespace voxel::bench {

namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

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
};

}  // namespace

std::vector<Variant> trade_variants() {
  std::vector<Variant> v;
  for (const char* p : {"fast", "balanced", "high"}) v.push_back({"preset", p, quality_preset(p)});
  const Quality base = quality_preset("balanced");
  auto sweep = [&](const std::string& family, const std::string& value, auto set) {
    Quality q = base;
    set(q);
    q.name = family + "=" + value;
    v.push_back({family, q.name, q});
  };
  for (double g : {0.003, 0.006, 0.01, 0.015, 0.025, 0.04})
    sweep("step_growth", number(g), [g](Quality& q) { q.step_growth = g; });
  for (double m : {0.25, 0.5, 1.0, 2.0}) sweep("step_min", number(m), [m](Quality& q) { q.step_min = m; });
  sweep("sampling", "nearest", [](Quality& q) { q.sampling = Sampling::nearest; });
  sweep("sampling", "bilinear", [](Quality& q) { q.sampling = Sampling::bilinear; });
  for (int n : {1, 2, 3}) sweep("supersample", std::to_string(n), [n](Quality& q) { q.supersample = n; });
  sweep("fixed_point", "off", [](Quality& q) { q.fixed_point = false; });
  sweep("fixed_point", "on", [](Quality& q) { q.fixed_point = true; });
  for (double b : {-1e9, -2.0, -1.0, -0.5, 0.0, 1.0})
    sweep("lod_bias", b < -1e6 ? "level0" : number(b), [b](Quality& q) { q.lod_bias = b; });
  sweep("span_interpolation", "off", [](Quality& q) { q.span_interpolation = false; });
  sweep("span_interpolation", "on", [](Quality& q) { q.span_interpolation = true; });
  return v;
}

void mark_pareto(nlohmann::json& variants) {
  for (auto& a : variants) {
    bool dominated = false;
    for (const auto& b : variants) {
      const double am = a["ms"], ae = a["mae"], bm = b["ms"], be = b["mae"];
      if (bm <= am && be <= ae && (bm < am || be < ae)) {
        dominated = true;
        break;
      }
    }
    a["pareto"] = !dominated;
  }
}

nlohmann::json run_trade(const std::vector<SceneView>& views, const TradeSizes& sizes) {
  const std::vector<Variant> variants = trade_variants();
  nlohmann::json out = {{"sizes", {{"error", {sizes.error_w, sizes.error_h}}, {"large", {sizes.large_w, sizes.large_h}}}},
                        {"reps", sizes.reps},
                        {"views", nlohmann::json::array()}};
  RenderOptions with_depth;
  with_depth.want_depth = true;
  for (const SceneView& view : views) {
    Camera cam = view.camera;
    cam.width = sizes.error_w;
    cam.height = sizes.error_h;
    Camera cam_large = cam;
    cam_large.width = sizes.large_w;
    cam_large.height = sizes.large_h;
    progress("trade: " + view.title + ": reference");
    const RenderOutput ref = render(*view.terrain, cam, view.scene, quality_preset("reference"), with_depth);
    std::map<std::string, Measured> done;
    nlohmann::json rows = nlohmann::json::array();
    for (const Variant& v : variants) {
      const std::string key = knob_key(v.quality);
      auto it = done.find(key);
      if (it == done.end()) {
        Measured m;
        const RenderOutput img = render(*view.terrain, cam, view.scene, v.quality, with_depth);
        m.error = compare(img, ref);
        const Timing t = time_render(*view.terrain, cam, view.scene, v.quality, sizes.reps, false);
        m.ms = t.median_ms;
        m.depth_steps = t.depth_steps;
        it = done.emplace(key, m).first;
      }
      Measured& m = it->second;
      if (v.family == "preset" && m.ms_large < 0)
        m.ms_large = time_render(*view.terrain, cam_large, view.scene, v.quality, sizes.reps).median_ms;
      nlohmann::json row = {{"family", v.family},         {"label", v.label},         {"knobs", quality_json(v.quality)},
                            {"ms", m.ms},                 {"depth_steps", m.depth_steps}, {"mae", m.error.mae},
                            {"psnr", m.error.psnr},       {"depth_off_share", m.error.depth_off_share}};
      if (v.family == "preset") row["ms_large"] = m.ms_large;
      rows.push_back(row);
    }
    rows.push_back({{"family", "reference"}, {"label", "reference"}, {"knobs", quality_json(quality_preset("reference"))},
                    {"ms", ref.stats.ms}, {"depth_steps", ref.stats.depth_steps}, {"mae", 0.0}, {"psnr", 99.0},
                    {"depth_off_share", 0.0}});
    mark_pareto(rows);
    progress("trade: " + view.title + ": " + std::to_string(done.size()) + " distinct variants measured");
    out["views"].push_back({{"id", view.id},
                            {"title", view.title},
                            {"terrain", view.terrain->info().name},
                            {"camera", camera_json(cam)},
                            {"reference", {{"ms", ref.stats.ms}, {"depth_steps", ref.stats.depth_steps}}},
                            {"variants", rows}});
  }
  return out;
}

}  // namespace voxel::bench
