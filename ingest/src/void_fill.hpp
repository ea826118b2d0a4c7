#pragma once
// Void filling (--fill-distance N), one strip at a time: only voids that valid data encloses
// (enclosed_voids.hpp) and that lie at most N samples from valid data (Euclidean distance between
// sample centres, computed exactly by a distance transform: per column the nearest valid row,
// then Felzenszwalb & Huttenlocher's lower envelope per row). Voids outside the data's footprint
// or farther than N stay NaN (nodata). N = 0 fills nothing.
//
// The filled heights solve Laplace's equation (the 5-point stencil) over the fillable voids: each
// is the mean of its 4 neighbours, valid neighbours fixed (Dirichlet), unfillable voids and the
// window's edge ignored (Neumann). A harmonic fill is smooth and reproduces a plane exactly, and
// it has no preferred directions (the eight-ray fill it replaces drew straight streaks). It is
// solved by successive over-relaxation, started from the nearest valid height, to a change below
// 1e-6 of the window's height range per sweep.
//
// Approximation: the solve sees the strip plus 2 N rows either side (fill_halo), not the whole
// void. A void taller than that is cut by a Neumann edge, which couples it to the far rim less
// than the whole solve would; the difference decays as exp(-pi * 2N / width) into the strip and
// every fillable void is at most 2 N wide, so it is below 5 % of the rim's height difference
// there. Voids shorter than 2 N rows past the strip are solved exactly as a whole.
#include <cstdint>

#include "enclosed_voids.hpp"
#include "grid.hpp"

namespace voxel::ingest_detail {

// Rows a strip's window needs beyond the strip on either side (fewer at the grid's edges).
inline int fill_halo(int max_distance) { return max_distance > 0 ? 2 * max_distance : 0; }

// `window` holds grid rows [wa, wa + window.height) with NaN voids, including fill_halo rows above
// and below [y0, y1) where the grid has them. `enclosed` (grid coordinates) says which voids may
// be filled. Returns rows [y0, y1) filled; `filled` is raised by the number of samples filled.
Raster<float> fill_rows(const Raster<float>& window, int wa, int y0, int y1, int max_distance,
                        const EnclosedVoids& enclosed, std::int64_t& filled);

}  // namespace voxel::ingest_detail
