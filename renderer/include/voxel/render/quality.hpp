#pragma once
// Quality presets: named sets of knobs over the sweep. See docs/accuracy.md for each preset's
// measured time and error against `reference`.
#include <optional>
#include <string>
#include <vector>

namespace voxel {

enum class Sampling { nearest, bilinear };

struct Quality {
  std::string name = "custom";
  bool reference = false;  // the exact image: Lipschitz-safe march + Illinois false position, double precision
  Sampling sampling = Sampling::nearest;
  double step_min = 1.0;            // depth step near the camera, cells
  double step_growth = 0.02;        // step k = 1, 2, ... is max(step_min + k * step_increment, step_growth * d), cells
  double step_increment = 0;        // the classic loop's growth: +0.005 cells a step (s-macke/VoxelSpace)
  int supersample = 1;              // n: n x n samples per pixel
  bool span_interpolation = false;  // blend colour/depth along a span between two depth samples
  // A sample is projected at d + span_shift x its step (to the next depth), [0, 1): a flat span
  // then stands for the depths around d rather than only those before it (0: the classic loop).
  double span_shift = 0;
  double lod_bias = 0.0;  // level = floor(log2(d / F * 2^bias)); large negative = always level 0
  // The screen-space error the sweep may make from skipped terrain, in pixels (`tolerance`):
  // it skips the depth steps over which the blocks' height range, projected, stays within it
  // (docs/camera.md). Unset: every step of the schedule (the presets). `reference` ignores it.
  std::optional<double> tolerance;
};

// "fast", "balanced", "high", "reference"; throws Error naming `quality` otherwise.
Quality quality_preset(const std::string& name);
std::vector<std::string> quality_names();

// The tolerance a render with `q` works to, as the X-Voxel-Tolerance header says it: "exact" for
// `reference` (no sweep), the tolerance in pixels when set, else "0" (a preset sweeps every step
// of its schedule: it skips none).
std::string tolerance_text(const Quality& q);

}  // namespace voxel
