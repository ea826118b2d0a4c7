#pragma once
// The speed/accuracy trade: each preset and one-knob sweeps around `balanced`, rendered on every
// scene view, timed, and compared with `reference`.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_scenes.hpp"

namespace voxel::bench {

struct Variant {
  std::string family;  // "preset", or the knob swept: "step_growth", "sampling", ...
  std::string label;   // "fast", "step_growth=0.004", ...
  Quality quality;
};

// The classic Voxel Space loop (s-macke/VoxelSpace and its ports) as knobs of this sweep: nearest
// samples of level 0, flat spans, a step of 1 cell growing by 0.005 cells a step.
Quality classic_sweep();

// The tolerance curve's base (Quality::tolerance): nearest samples and blended spans on a finer
// schedule than fast's, which the tolerance coarsens where the ground allows; and the tolerances
// the curve sweeps.
Quality tolerance_base();
// The curves drawn per view: "flat", fast's sampling and flat span writer on the same finer
// schedule (tolerance_flat_base), and "blended", tolerance_base's.
Quality tolerance_flat_base();
struct CurveBase {
  std::string spans;  // "flat" or "blended"
  Quality quality;
};
std::vector<CurveBase> curve_bases();
std::vector<double> curve_tolerances();

// fast, balanced, high, classic, then the sweeps (each sweep includes balanced's own value).
std::vector<Variant> trade_variants();

struct TradeSizes {
  int error_w = 480, error_h = 270;   // error and the plotted time
  int large_w = 1280, large_h = 720;  // presets are also timed here
  int reps = 9;                       // timing rounds at the error size (median); half at the large size
};

// results["views"][k] = {id, title, camera, reference{ms}, variants[{family, label, knobs, ms,
// ms_large, depth_steps, mae, psnr, depth_off_share, image, pareto}], curve[{tolerance, spans, ms,
// mae, psnr, depth_steps}], curve_bases[{spans, knobs}]}; "image" is a hash of the variant's 8-bit image (the same
// string: the same pixels). The curve's points are timed in the same rounds as the variants. Without `knobs`, only the
// presets, classic and the curve, and no time at the large size (the random views).
nlohmann::json run_trade(const std::vector<SceneView>& views, const TradeSizes& sizes = {}, bool knobs = true);

// Marks "pareto": true on the variants no other variant beats in both ms and mae. Variants with
// the same "image" are one point: only the timing noise of the shared machine tells them apart
// (a level-of-detail bias where the map has no coarser level), so neither beats the other.
void mark_pareto(nlohmann::json& variants);

}  // namespace voxel::bench
