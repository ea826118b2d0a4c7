#include "enclosed_voids.hpp"

#include <algorithm>

namespace voxel::ingest_detail {

EnclosedVoids::EnclosedVoids(int width, int r0, int r1)
    : width_(width), r0_(r0), r1_(r1), bits_((std::size_t(width) * std::size_t(r1 - r0) + 63) / 64, 0) {}

bool EnclosedVoids::any_in_rows(int y0, int y1) const {
  for (int r = std::max(y0, r0_); r < std::min(y1, r1_); ++r)
    for (int c = 0; c < width_; ++c)
      if (enclosed(c, r)) return true;
  return false;
}

}  // namespace voxel::ingest_detail
