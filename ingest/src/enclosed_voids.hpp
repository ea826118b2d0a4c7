#pragma once
// Which voids valid data encloses: the fill rule's "inside the data" test (docs/ingest.md).
//
// A void sample is enclosed when every 4-connected path of void samples from it to the raster's
// edge is blocked, i.e. its 4-connected void component touches no edge sample. 4-connectivity of
// voids is the dual of 8-connectivity of valid data: a border drawn with diagonal steps (as a
// rasterised country outline is) still closes. The rest (beyond a country's border, a swath's
// edge, a warp's footprint) is "outside" and never filled.
//
// The whole raster's connectivity is found in two streaming passes (void_components.hpp); this is
// the answer for a window of rows [r0, r1), one bit per sample, in grid coordinates.
#include <cstdint>
#include <vector>

namespace voxel::ingest_detail {

class EnclosedVoids {
 public:
  EnclosedVoids() = default;
  EnclosedVoids(int width, int r0, int r1);
  void mark_void(int c, int r) { bits_[index(c, r) >> 6] |= std::uint64_t(1) << (index(c, r) & 63); }
  // False outside the window's rows.
  bool enclosed(int c, int r) const {
    return r >= r0_ && r < r1_ && ((bits_[index(c, r) >> 6] >> (index(c, r) & 63)) & 1);
  }
  // True when any sample of rows [y0, y1) is an enclosed void.
  bool any_in_rows(int y0, int y1) const;

 private:
  std::size_t index(int c, int r) const { return std::size_t(r - r0_) * std::size_t(width_) + std::size_t(c); }
  int width_ = 0, r0_ = 0, r1_ = 0;
  std::vector<std::uint64_t> bits_;
};

}  // namespace voxel::ingest_detail
