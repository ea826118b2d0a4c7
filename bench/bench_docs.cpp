#include "bench_docs.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"

namespace voxel::bench {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kBegin = "<!-- bench:begin -->";
constexpr const char* kEnd = "<!-- bench:end -->";

std::string pct(double share) { return fixed_text(100 * share, 1) + " %"; }

std::string knobs_text(const json& k) {
  if (k["reference"].get<bool>())
    return "exact march + Illinois false position, double, " + std::to_string(k["supersample"].get<int>()) + "x" +
           std::to_string(k["supersample"].get<int>()) + " samples, level 0";
  std::ostringstream s;
  s << k["sampling"].get<std::string>() << ", step ";
  const double increment = k.value("step_increment", 0.0), growth = k["step_growth"].get<double>();
  const double step_min = k["step_min"].get<double>();
  if (increment > 0 && growth > 0)
    s << "max(" << step_min << " + " << increment << " k, " << growth << " d)";
  else if (increment > 0)
    s << step_min << " + " << increment << " k (k: the step's number)";
  else  // the sweep's step is max(step_min + increment k, growth d) (quality.hpp)
    s << "max(" << step_min << ", " << growth << " d)";
  s << ", " << k["supersample"].get<int>() << "x" << k["supersample"].get<int>() << ", spans "
    << (k["span_interpolation"].get<bool>() ? "blended" : "flat");
  if (const double shift = k.value("span_shift", 0.0); shift > 0) s << " projected " << shift << " step on";
  s << ", ";
  if (k["lod_bias"].get<double>() < -1e6)
    s << "level 0 only";
  else
    s << "lod bias " << k["lod_bias"].get<double>();
  return s.str();
}

const json* find_label(const json& variants, const std::string& label) {
  for (const auto& v : variants)
    if (v["label"] == label) return &v;
  return nullptr;
}

void preset_tables(std::ostringstream& md, const json& trade) {
  const auto& views = trade["views"];
  if (views.empty()) return;
  md << "### Presets\n\n| preset | knobs |\n|---|---|\n";
  for (const auto& v : views[0]["variants"])
    if (v["family"] == "preset" || v["family"] == "classic" || v["family"] == "reference")
      md << "| " << v["label"].get<std::string>() << " | " << knobs_text(v["knobs"]) << " |\n";
  const auto& s = trade["sizes"];
  md << "\nTime per frame (median of " << trade["reps"]
     << " rounds, each rendering every variant once; render only) at " << s["error"][0] << "x" << s["error"][1]
     << " and " << s["large"][0] << "x" << s["large"][1] << "; error against `reference` at " << s["error"][0] << "x"
     << s["error"][1]
     << ". *Front* says whether the preset is on the Pareto front of every variant measured on that view; "
        "otherwise the fastest variant at least as accurate is named.\n\n"
     << "| scene | preset | ms " << s["error"][0] << "x" << s["error"][1] << " | ms " << s["large"][0] << "x"
     << s["large"][1]
     << " | MAE (0..255) | PSNR dB | depth off > 1 % | front |\n|---|---|---:|---:|---:|---:|---:|---|\n";
  for (const auto& view : views) {
    for (const auto& v : view["variants"]) {
      if (v["family"] != "preset" && v["family"] != "classic" && v["family"] != "reference") continue;
      std::string front = v["pareto"].get<bool>() ? "on" : "";
      if (!v["pareto"].get<bool>()) {
        const json* best = nullptr;
        for (const auto& w : view["variants"])
          if (w["mae"].get<double>() <= v["mae"].get<double>() && (!best || w["ms"] < (*best)["ms"])) best = &w;
        if (best)
          front = "off: `" + (*best)["label"].get<std::string>() + "` " + fixed_text((*best)["ms"], 1) + " ms, MAE " +
                  fixed_text((*best)["mae"], 2);
      }
      md << "| " << view["title"].get<std::string>() << " | " << v["label"].get<std::string>() << " | "
         << fixed_text(v["ms"], 1) << " | "
         << (v.contains("ms_large") ? fixed_text(v["ms_large"], 1) : std::string("-")) << " | "
         << fixed_text(v["mae"], 2) << " | " << fixed_text(v["psnr"], 1) << " | " << pct(v["depth_off_share"]) << " | "
         << front << " |\n";
    }
  }
}

void sweep_table(std::ostringstream& md, const json& trade) {
  const auto& views = trade["views"];
  if (views.empty()) return;
  md << "\n### Knob sweeps around `balanced` (one knob changed at a time; mean over the " << views.size()
     << " views)\n\nTime relative to `balanced` is the geometric mean of the per-view ratios.\n\n"
     << "| knob = value | time / balanced | MAE | PSNR dB | depth off > 1 % | on front (views) |\n"
        "|---|---:|---:|---:|---:|---:|\n";
  for (const auto& v0 : views[0]["variants"]) {
    if (v0["family"] == "preset" || v0["family"] == "classic" || v0["family"] == "reference") continue;
    const std::string label = v0["label"];
    double log_ratio = 0, mae = 0, psnr = 0, off = 0;
    int front = 0, n = 0;
    for (const auto& view : views) {
      const json* v = find_label(view["variants"], label);
      const json* b = find_label(view["variants"], "balanced");
      if (!v || !b) continue;
      log_ratio += std::log((*v)["ms"].get<double>() / (*b)["ms"].get<double>());
      mae += (*v)["mae"].get<double>();
      psnr += (*v)["psnr"].get<double>();
      off += (*v)["depth_off_share"].get<double>();
      front += (*v)["pareto"].get<bool>();
      ++n;
    }
    if (!n) continue;
    md << "| " << label << " | " << fixed_text(std::exp(log_ratio / n), 2) << " | " << fixed_text(mae / n, 2) << " | "
       << fixed_text(psnr / n, 1) << " | " << pct(off / n) << " | " << front << "/" << n << " |\n";
  }
}

// Whether at the time of `label` (classic, fast) a point of the view's tolerance curve has lower
// MAE: the cell text, and `beaten` counts the views where one has.
std::string at_time_of(const json& view, const char* label, int& beaten) {
  const json* v = find_label(view["variants"], label);
  if (!v) return "-";
  const json* p = best_curve_point_within(view["curve"], (*v)["ms"].get<double>());
  if (!p) return std::string("none as fast (") + fixed_text((*v)["ms"], 1) + " ms)";
  const bool lower = (*p)["mae"].get<double>() < (*v)["mae"].get<double>();
  beaten += lower;
  const std::string spans = p->value("spans", "");
  return (spans.empty() ? "" : spans + " ") + number_text((*p)["tolerance"].get<double>()) + " px: MAE " +
         fixed_text((*p)["mae"], 2) + " vs " + fixed_text((*v)["mae"], 2) + (lower ? " (lower)" : " (not lower)");
}

struct Dominance {
  int views = 0, classic = 0, fast = 0;
};

// One row a view: the curve's points (tolerance: ms / MAE) and the two comparisons.
Dominance curve_rows(std::ostringstream& md, const json& views, bool with_camera) {
  Dominance n;
  for (const auto& view : views) {
    if (!view.contains("curve")) continue;
    ++n.views;
    std::string cells, spans;  // each curve's points after its name ("flat: ", "blended: ") when it has one
    for (const auto& p : view["curve"]) {
      const std::string s = p.value("spans", "");
      const bool first = cells.empty() || s != spans;
      if (!cells.empty()) cells += first ? "; " : ", ";
      if (first && !s.empty()) cells += s + ": ";
      spans = s;
      cells +=
          number_text(p["tolerance"].get<double>()) + ": " + fixed_text(p["ms"], 1) + " / " + fixed_text(p["mae"], 2);
    }
    md << "| " << view["title"].get<std::string>();
    if (with_camera) {
      const json& c = view["camera"];
      md << " | " << fixed_text(c["x"], 0) << ", " << fixed_text(c["y"], 0) << ", " << fixed_text(c["z_cells"], 0)
         << " / " << fixed_text(c["heading"], 0) << " / " << fixed_text(c["pitch"], 0);
    }
    md << " | " << cells << " | " << at_time_of(view, "classic", n.classic) << " | " << at_time_of(view, "fast", n.fast)
       << " |\n";
  }
  return n;
}

// Per view: the tolerance sweep's points, and whether at the time of `classic` and of `fast` a
// tolerance has lower MAE than they do; then the random views (issue 28) and the count of both.
void curve_table(std::ostringstream& md, const json& trade) {
  const auto& views = trade["views"];
  if (views.empty() || !views[0].contains("curve")) return;
  std::string bases;  // the curves' knobs: one curve (curve_knobs), or each of curve_bases by its spans
  if (views[0].contains("curve_bases"))
    for (const auto& b : views[0]["curve_bases"])
      bases += (bases.empty() ? "" : "; ") + b["spans"].get<std::string>() + ": " + knobs_text(b["knobs"]);
  else
    bases = knobs_text(views[0]["curve_knobs"]);
  md << "\n### Tolerance curves (" << bases
     << ", with `tolerance` in pixels; timed in the same rounds as the variants)\n\n"
     << "Each cell of a curve is tolerance: ms / MAE. *At classic's time*: the curve point of lowest MAE "
        "no slower than `classic`, and whether its MAE is lower; likewise for `fast`.\n\n"
     << "| scene | curve | at classic's time | at fast's time |\n|---|---|---|---|\n";
  const Dominance fixed = curve_rows(md, views, false);
  md << "\nA tolerance beats `classic` at its time on " << fixed.classic << " of " << fixed.views
     << " views, `fast` on " << fixed.fast << " of " << fixed.views << ".\n";
  if (!trade.contains("random_views") || trade["random_views"].empty()) return;
  const auto& random = trade["random_views"];
  md << "\n### Tolerance curves on random views (seed " << trade.value("random_seed", 0) << ", " << random.size()
     << " views over the three terrains: camera over the middle 80 % of the map, any heading, pitch -40..0 deg, "
        "15..600 m above the ground; presets and classic timed with the curve as above)\n\n"
     << "| view | camera x, y, z (cells) / heading / pitch | curve | at classic's time | at fast's time |\n"
        "|---|---|---|---|---|\n";
  const Dominance r = curve_rows(md, random, true);
  md << "\n**Dominance.** At `classic`'s time a tolerance has lower MAE on " << fixed.classic << " of " << fixed.views
     << " views of the suite and " << r.classic << " of " << r.views << " random views (" << fixed.classic + r.classic
     << " of " << fixed.views + r.views << "); at `fast`'s time on " << fixed.fast << " of " << fixed.views << " and "
     << r.fast << " of " << r.views << " (" << fixed.fast + r.fast << " of " << fixed.views + r.views << ").\n";
}

void ingest_tables(std::ostringstream& md, const json& in) {
  if (in.contains("skipped")) {
    md << "\n### Ingest\n\nSkipped: " << in["skipped"].get<std::string>() << "\n";
    return;
  }
  md << "\n### Ingest: 8 against 16-bit heights (Longyearbyen, " << in["image_size"][0] << "x" << in["image_size"][1]
     << " images rendered with `high`)\n\n"
     << "| bits | scale m/code | height error mean / max m | ingest s | view | MAE vs 16-bit reference | MAE vs 16-bit "
        "high | depth off vs 16-bit high |\n"
        "|---:|---:|---:|---:|---|---:|---:|---:|\n";
  for (const auto& r : in["bits"])
    for (const auto& im : r["image"])
      md << "| " << r["bits"] << " | " << fixed_text(r["scale_m"], 4) << " | "
         << fixed_text(r["height_error"]["mean_abs_m"], 3) << " / " << fixed_text(r["height_error"]["max_abs_m"], 3)
         << " | " << fixed_text(r["ingest_seconds"], 2) << " | " << im["view"].get<std::string>() << " | "
         << fixed_text(im["high_vs_reference16"]["mae"], 2) << " | " << fixed_text(im["high_vs_high16"]["mae"], 2)
         << " | " << pct(im["high_vs_high16"]["depth_off_share"]) << " |\n";
  md << "\n### Ingest: warp resampling (round trip UTM 33N -> WGS 84 -> UTM 33N with gdalwarp's engine)\n\n"
     << "| resampling | warp s (both ways) | height error mean / RMS / max m | view | MAE vs 16-bit high | depth off "
        "|\n"
        "|---|---:|---:|---|---:|---:|\n";
  for (const auto& r : in["warp"])
    for (const auto& im : r["image"]) {
      const auto& e = r["height_error_round_trip"];
      md << "| " << r["resampling"].get<std::string>() << " | " << fixed_text(r["warp_seconds_both_ways"], 2) << " | "
         << fixed_text(e["mean_abs_m"], 3) << " / " << fixed_text(e["rms_m"], 3) << " / "
         << fixed_text(e["max_abs_m"], 2) << " | " << im["view"].get<std::string>() << " | "
         << fixed_text(im["high_vs_high16"]["mae"], 2) << " | " << pct(im["high_vs_high16"]["depth_off_share"])
         << " |\n";
    }
  md << "\n### Ingest: hillshade algorithm (grey levels 1..255; azimuth 315, altitude 45)\n\n"
     << "| algorithm | ingest s (Longyearbyen) | gdaldem s | vs gdaldem mean / max | vs exact shade of a Gaussian hill "
        "mean / max |\n"
        "|---|---:|---:|---:|---:|\n";
  for (const auto& r : in["hillshade"]) {
    const auto& g = r["vs_gdaldem_longyearbyen"];
    const auto& x = r["vs_exact_gaussian_hill"];
    md << "| " << r["algorithm"].get<std::string>() << " | " << fixed_text(r["ingest_seconds"], 2) << " | "
       << fixed_text(r["gdaldem_seconds"], 3) << " | " << fixed_text(g["mean_abs_grey"], 3) << " / "
       << fixed_text(g["max_abs_grey"], 1) << " | "
       << (x.is_null() ? std::string("n/a (no single sun)")
                       : fixed_text(x["mean_abs_grey"], 3) + " / " + fixed_text(x["max_abs_grey"], 1))
       << " |\n";
  }
  for (const auto& n : in["notes"]) md << "\n- " << n.get<std::string>();
  md << "\n";
}

void scaling_tables(std::ostringstream& md, const json& sc) {
  md << "\n### Cost against work (`" << sc["quality"].get<std::string>()
     << "`, synthetic 16384^2 dataset; ms is the minimum of 7 renders, the median beside it)\n\n"
     << "Work is columns x depth steps (each column of a strip takes every step of its strip). Near "
        "linear means a near constant ns per column step.\n\n"
     << "| image | pixels | distance | ms (min) | ms (median) | column steps (M) | ns / column step | ns / pixel |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const char* part : {"pixels", "distance"})
    for (const auto& r : sc[part])
      md << "| " << r["width"] << "x" << r["height"] << " | " << r["pixels"] << " | " << r["distance"] << " | "
         << fixed_text(r["ms"], 1) << " | " << fixed_text(r["ms_median"], 1) << " | "
         << fixed_text(r["column_steps"].get<double>() / 1e6, 2) << " | " << fixed_text(r["ns_per_column_step"], 2)
         << " | " << fixed_text(r["ns_per_pixel"], 1) << " |\n";
  if (sc.contains("model") && !sc["model"].is_null())
    md << "\nLeast-squares line over these rows, ms = c + a x column steps: c = "
       << fixed_text(sc["model"]["ms_per_frame"], 2)
       << " ms per frame, a = " << fixed_text(sc["model"]["ns_per_column_step"], 1)
       << " ns per column step; worst row off the line by "
       << fixed_text(100 * sc["model"]["max_relative_residual"].get<double>(), 0) << " %.\n";
  md << "\n### Same view over a small and a large dataset (tile cache budget "
     << (sc["cache_budget_bytes"].get<std::uint64_t>() >> 20)
     << " MiB; a tile is its height and colour PNG, decoded)\n\n"
        "| view | dataset | tiles in dataset | tiles read | cache MiB | VmRSS before / after MiB | first frame ms | ms "
        "|\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : sc["dataset_size"])
    md << "| " << r["view"].get<std::string>() << " | " << r["side"] << "^2 | " << r["tiles_in_dataset"] << " | "
       << r["tiles_loaded_after_timing"] << " | " << fixed_text(r["cache_bytes"].get<double>() / 1048576.0, 1) << " | "
       << r["rss_before_kib"].get<std::uint64_t>() / 1024 << " / " << r["rss_after_kib"].get<std::uint64_t>() / 1024
       << " | " << fixed_text(r["ms_first_frame"], 0) << " | " << fixed_text(r["ms"], 1) << " |\n";
  if (sc.contains("moving")) {
    md << "\n### Six wide views marching across the 16384^2 dataset through a 16 MiB cache\n\n"
          "| view | tiles read (total) | tiles pinned by the view | cache MiB (budget 16) | evictions | VmRSS MiB |\n"
          "|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& r : sc["moving"])
      md << "| " << r["view"] << " | " << r["tiles_loaded"] << " | " << r["tiles_pinned"] << " | "
         << fixed_text(r["cache_bytes"].get<double>() / 1048576.0, 1) << " | " << r["evictions"] << " | "
         << r["rss_kib"].get<std::uint64_t>() / 1024 << " |\n";
  }
}

}  // namespace

const json* best_curve_point_within(const json& curve, double ms) {
  const json* best = nullptr;
  for (const auto& p : curve)
    if (p["ms"].get<double>() <= ms && (!best || p["mae"].get<double>() < (*best)["mae"].get<double>())) best = &p;
  return best;
}

std::string results_markdown(const json& results) {
  std::ostringstream md;
  const auto& m = results["machine"];
  md << "Generated by `voxel bench --suite --update-docs` on " << m["date"].get<std::string>() << ": "
     << m["cpu"].get<std::string>() << ", " << m["cores"] << " cores, "
     << (m["mem_total_kib"].get<std::uint64_t>() >> 20) << " GiB, " << m["compiler"].get<std::string>() << ". "
     << m["note"].get<std::string>() << ". Suite run time " << fixed_text(results["seconds"], 0) << " s.\n\n";
  for (const auto& s : results["skipped"]) md << "- skipped: " << s.get<std::string>() << "\n";
  if (results.contains("trade")) {
    preset_tables(md, results["trade"]);
    sweep_table(md, results["trade"]);
    curve_table(md, results["trade"]);
  }
  if (results.contains("ingest")) ingest_tables(md, results["ingest"]);
  if (results.contains("scaling")) scaling_tables(md, results["scaling"]);
  return md.str();
}

void update_docs(const fs::path& source_root, const fs::path& out, const json& results) {
  const fs::path doc = source_root / "docs" / "accuracy.md";
  std::ifstream in(doc);
  if (!in) throw Error(doc.string(), "cannot read it");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  // The markers count only as whole lines, so prose may quote them.
  const std::string begin_line = std::string("\n").append(kBegin).append("\n");
  const std::string end_line = std::string("\n").append(kEnd).append("\n");
  const auto b = text.find(begin_line), e = text.find(end_line);
  if (b == std::string::npos || e == std::string::npos || e < b)
    throw Error(doc.string(),
                std::string("needs the markers ") + kBegin + " and " + kEnd + " around the generated block");
  const std::string updated =
      text.substr(0, b + 1 + std::string(kBegin).size()) + "\n" + results_markdown(results) + text.substr(e);
  const fs::path tmp = doc.string() + ".tmp";
  {
    std::ofstream o(tmp);
    o << updated;
    if (!o) throw Error(tmp.string(), "write failed");
  }
  fs::rename(tmp, doc);
  if (fs::exists(out / "trade.png"))
    fs::copy_file(out / "trade.png", source_root / "docs" / "trade.png", fs::copy_options::overwrite_existing);
}

}  // namespace voxel::bench
