#pragma once
// Ambient occlusion baked into the colour (--ao): the sky-view factor (Zaksek, Ostir & Kokalj
// 2011), SVF = 1 - (1/N) sum_k sin(max(0, gamma_k)), where gamma_k is the horizon elevation angle
// in direction k = 0..N-1 (azimuths 360 k / N degrees) within `radius` samples. 1 on open flat
// ground, 0.5 at the bottom of an infinitely deep slot, lower in a pit. Multiplied into the
// colour like the shade (colour x shade / 255 x SVF).
//
// The ray of direction k visits the samples nearest to t (cos a, sin a), t = 1..radius (each once),
// with their true distance in metres (x east: dx_m, y south: dy_m), heights times z. Nodata
// samples neither occlude nor get a value (NaN); the ray stops where its exact point t (cos a,
// sin a) leaves the outermost sample centres (wraps in x for a periodic map). Nearest samples instead of an exact line
// integral: against a brute-force bilinear horizon scan the SVF differs by at most the tolerance measured in
// tests/ingest (ao_test.cpp). Cost: N x radius lookups per sample (docs/ingest.md has the timing).
#include "grid.hpp"

namespace voxel::ingest_detail {

struct AoParams {
  int directions = 16;  // N >= 4
  int radius = 32;      // samples >= 1
  double z = 1;         // vertical factor (exaggeration)
  bool periodic_x = false;
};

// SVF of rows [r0, r1) of z (the other rows are context the rays may cross).
Raster<float> sky_view(const Raster<float>& z, int r0, int r1, double dx_m, double dy_m, const AoParams& p);

}  // namespace voxel::ingest_detail
