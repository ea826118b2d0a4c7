#pragma once
// Makes a map tile seamlessly (periodic). Each row (then each column) is seen as a circle with a
// jump in value and a mismatch in slope at the wrap (between sample n-1 and sample 0); both are
// removed by a correction spread over a border band of `band` samples on each side:
//   value part  -+ (e / 2) * phi(t),   phi = 1 - smootherstep (flat at both ends: C2 joins)
//   slope part     a * band * psi(t),  psi(t) = t (1 - t)^3 (slope a at the seam, 0 inside)
// with t = k / band, k counted from the edge; e = jump - mean edge slope, a = half the slope
// mismatch. The correction's curvature is about 1.5 e / band^2 inside the band and zero at the
// seam, so with a band of a quarter of the map the seam ends up no rougher than the interior.
//
// Streaming form: rows are corrected one at a time (fix_line); the column correction depends
// only on rows 0, 1, n-2, n-1 (after their row correction), so ColumnFix is computed from those
// four rows once and then applied to any row by its global index.
#include <vector>

namespace voxel::ingest_detail {

int periodic_band(int width, int height);  // max(4, min(w, h) / 4), at most half the side

// Corrects one line of n samples at stride `stride` in place.
void fix_line(float* line, int n, int stride, int band);

struct ColumnFix {
  int height = 0, band = 0;
  std::vector<double> e, a;  // per column
  // rows 0, 1, height-2, height-1 of the (row-corrected) map, each `width` samples.
  static ColumnFix from_edge_rows(const float* r0, const float* r1, const float* rm2, const float* rm1, int width,
                                  int height, int band);
  // Corrects `row` (width samples), which is global row j in [0, height).
  void apply(float* row, int j) const;
};

}  // namespace voxel::ingest_detail
