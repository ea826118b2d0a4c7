#pragma once
// What the sweep's columns remember from one depth step to the next (sweep.cpp, and its
// eight-column loop in sweep_avx2.hpp, which share it): the y-buffer and, for spans blended
// between two samples, each column's previous sample: its projected edge, depth and colour.
#include <algorithm>
#include <cmath>
#include <vector>

#include "strip.hpp"
#include "voxel/render/texel.hpp"

namespace voxel {

struct Columns {
  std::vector<int> ybuf;  // rows [0, ybuf[k]) of column k are still empty
  // Blending only: column k's previous sample (Projection::edge, depth, colour); edge NaN: none.
  std::vector<double> prev_edge, prev_d;
  std::vector<Pixel> prev_color;
  int open = 0;  // columns not yet full

  Columns(int columns, int rows, bool blend) : ybuf(columns, rows), open(columns) {
    if (!blend) return;
    prev_edge.assign(columns, NAN);
    prev_d.assign(columns, 0);
    prev_color.assign(columns, 0);
  }
};

// The lowest row still empty in any column: a sample projecting at or below it draws nothing.
inline int lowest_empty(const Columns& cols) {
  int m = 0;
  for (const int y : cols.ybuf) m = std::max(m, y);
  return m;
}

// The span [top, empty) of sample column s for a sample at `edge` (depth d, colour c) when the
// column's previous sample was at q_edge (q_d, q_color): blended between the two, t = 0 at
// q_edge, 1 at edge, linear in screen rows; flat in c without a previous sample above this one.
// Screen-linear t is off the perspective-correct one (1/depth linear in rows) by at most
// (sqrt(r) - 1) / (sqrt(r) + 1) of the way, r = d / q_d; one depth step, max(step_min, step_growth
// d), makes r - 1 = max(step_min / d, step_growth): for `balanced` 10 % at d = 10 (2.4 % of the
// way), 1 % from d = 100 cells on (0.25 %); for `high` 2.5 % at d = 10 (0.6 %).
// Always inlined: called once per span from the sweep's innermost loop, where GCC's size
// heuristics once left it out of line (docs/performance.md, "Inlining").
[[gnu::always_inline]] inline void blended_span(StripWriter& out, int s, int top, int empty, double q_edge, double q_d,
                                                Pixel q_color, double edge, double d, Pixel c) {
  if (q_edge - edge > 1e-9) {  // (false for a NaN q_edge)
    const double dt = -1.0 / (q_edge - edge), t0 = (q_edge - top) / (q_edge - edge);
    out.gradient_span(s, top, empty, q_color, c, t0, dt, q_d + (d - q_d) * t0, (d - q_d) * dt);
  } else {
    out.span(s, top, empty, c, d);
  }
}

}  // namespace voxel
