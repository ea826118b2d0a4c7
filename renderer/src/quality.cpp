#include "voxel/render/quality.hpp"

#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"

namespace voxel {

// The knobs of each preset; docs/accuracy.md has their measured time and error.
Quality quality_preset(const std::string& name) {
  Quality q;
  q.name = name;
  if (name == "fast") {  // the classic look: nearest samples, coarse steps, one span per step
    q.sampling = Sampling::nearest;
    q.step_min = 1.0;
    q.step_growth = 0.015;
    q.span_shift = 0.25;  // docs/accuracy.md: lower MAE on every view than 0, at the same time
    // Texels up to two pixels across: a flat span already stands for 3.6-14 pixels of ground in
    // depth (480-1920 wide), and the coarser level is a quarter of the memory traffic (docs/accuracy.md).
    q.lod_bias = 1.0;
  } else if (name == "balanced") {  // bilinear, finer steps, spans blended between steps
    q.sampling = Sampling::bilinear;
    q.step_min = 1.0;
    q.step_growth = 0.01;
    q.span_interpolation = true;
    q.lod_bias = -0.5;
  } else if (name == "high") {  // as balanced, finer still, 2x2 samples per pixel
    q.sampling = Sampling::bilinear;
    q.step_min = 0.25;
    q.step_growth = 0.003;
    q.span_interpolation = true;
    q.supersample = 2;
    q.lod_bias = -1.0;
  } else if (name == "reference") {  // the contract's exact image
    q.reference = true;
    q.sampling = Sampling::bilinear;
    q.supersample = 3;
    q.step_min = 0;
    q.step_growth = 0;
    q.lod_bias = -1e9;
  } else {
    throw Error("quality", "'" + name + "' is not one of fast, balanced, high, reference");
  }
  return q;
}

std::vector<std::string> quality_names() { return {"fast", "balanced", "high", "reference"}; }

std::string tolerance_text(const Quality& q) {
  if (q.reference) return "exact";
  return q.tolerance ? number_text(*q.tolerance) : "0";
}

}  // namespace voxel
