#pragma once
// What feeds the sweep's loop (sweep.cpp): the depth schedule, the ground line a depth step
// reads (the contract's P(d), written here once) and the screen row of a height at that depth.
#include <cmath>
#include <cstdint>
#include <vector>

#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"

namespace voxel {

class PinnedView;

// The contract's ground point under column u at depth d: P(d) = c + d (f + u r), in level-0 cells
// (docs/camera.md). d >= 0 along f; u = (column + 0.5 - W / 2) / F.
struct GroundPoint {
  double x, y;
};
inline GroundPoint ground_point(const View& v, double cam_x, double cam_y, double d, double u) {
  return {cam_x + d * (v.fx + u * v.rx), cam_y + d * (v.fy + u * v.ry)};
}

// One depth of the sweep: d in cells and the map level read there.
struct DepthStep {
  double d;
  int level;
  double d_project;  // where its sample is projected: d + span_shift x the step to the next depth
};

// d_0 = d_near, d_{k+1} = d_k + max(step_min + (k + 1) step_increment, step_growth d_k), while
// d <= d_far (the classic loop grows its step before the first: 1.005, 1.010, ...).
// The same for every strip, so it is made once per render.
std::vector<DepthStep> depth_schedule(const Quality& q, const PinnedView& terrain, double near, double far);

// Depths at which no terrain can show: with the camera above the highest terrain (z_top, water
// included), a point no higher projects below the bottom sample row while d <= this depth
// (horizon + F (z_cam - z_top) / d >= rows + 1). 0 when anything may show; infinite when the
// horizon is at or below the bottom row (the ground is never on screen). Curvature only lowers
// the terrain, so it keeps the bound.
inline double hidden_depth(double horizon, double focal, int rows, double z_cam, double z_top) {
  if (!(z_cam > z_top)) return 0;
  const double below = rows + 1.0 - horizon;  // rows from the horizon to past the bottom row
  return below > 0 ? focal * (z_cam - z_top) / below : INFINITY;
}

// Drops the steps that draw nothing: those before the last one projected at or under `hidden` (that one is
// kept, since a blended span starts from the step before it). The image is unchanged.
void drop_hidden_steps(std::vector<DepthStep>& steps, double hidden);

// The ground line of one depth across a strip's sample columns k = 0, 1, ...: column k reads
// level sample (x0 + k dx, y0 + k dy), i.e. P(d) of its column in the level's samples (minus 0.5
// for bilinear reads, which are centred on samples).
struct GroundLine {
  double x0, y0, dx, dy;
};
inline GroundLine ground_line(const View& v, double cam_x, double cam_y, double d, double u0, double focal,
                              double level_scale, double shift) {
  const GroundPoint p = ground_point(v, cam_x, cam_y, d, u0);
  // dP/dk = d r / F: the step between neighbouring sample columns.
  return {p.x * level_scale - shift, p.y * level_scale - shift, d * v.rx / focal * level_scale,
          d * v.ry / focal * level_scale};
}

// Screen rows at depth d: a terrain point of height code c (z = z0 + zs c cells) projects to
// row y_h - F (z - z_c) / d; `edge` is that minus 0.5, the row whose centre it passes.
struct Projection {
  double a, b;
  Projection(double horizon, double focal, double z_cam, double z0, double zs, double d)
      : a(horizon - focal * (z0 - z_cam) / d - 0.5), b(-focal * zs / d) {}
  double edge(float code) const { return a + b * double(code); }
};

// First row whose centre is on or below the projected point, ceil(edge), clamped at 0; `empty`
// when that is not above `empty` (also for NaN or infinite edges, so no conversion overflows).
inline int top_row(double edge, int empty) {
  if (!(edge < empty)) return empty;
  if (!(edge > 0)) return 0;
  const int t = int(edge);  // 0 < edge < empty: in range
  return t + (double(t) < edge);
}

}  // namespace voxel
