#pragma once
// The pyramid's one 2 x 2 rule, shared by every writer of levels (the map-pair pyramid built in
// memory, renderer/src/pyramid.cpp, and ingest's PyramidWriter, ingest/src/pyramid.cpp): level
// k+1 is ceil(w / 2) x ceil(h / 2) samples of level k; its sample (i, j) comes from the samples
// (2i + di, 2j + dj), di, dj in {0, 1}, that exist (2 x 2, or 2 x 1, 1 x 2, 1 x 1 at odd edges)
// and are valid. A coarse sample is nodata only when all its children are (issue 10).
#include <cstddef>

namespace voxel {

// valid(k): whether fine sample k (row-major index into the w x h level) counts (nodata does
// not). emit(c, children, n): coarse sample c (row-major index into the coarse level) from the
// n <= 4 valid children's indices, in row-major order; n = 0 means all its children are nodata.
template <class Valid, class Emit>
void downsample_2x2(int w, int h, Valid&& valid, Emit&& emit) {
  const int cw = (w + 1) / 2, ch = (h + 1) / 2;
  for (int j = 0; j < ch; ++j)
    for (int i = 0; i < cw; ++i) {
      std::size_t child[4];
      int n = 0;
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const int fi = 2 * i + di, fj = 2 * j + dj;
          if (fi >= w || fj >= h) continue;
          const std::size_t k = std::size_t(fj) * std::size_t(w) + std::size_t(fi);
          if (valid(k)) child[n++] = k;
        }
      emit(std::size_t(j) * std::size_t(cw) + std::size_t(i), static_cast<const std::size_t*>(child), n);
    }
}

}  // namespace voxel
