#pragma once
// Which voids valid data encloses: the fill rule's "inside the data" test (docs/ingest.md).
//
// A void sample is enclosed when every 4-connected path of void samples from it to the raster's
// edge is blocked, i.e. its 4-connected void component touches no edge sample. 4-connectivity of
// voids is the dual of 8-connectivity of valid data: a border drawn with diagonal steps (as a
// rasterised country outline is) still closes. The rest (beyond a country's border, a swath's
// edge, a warp's footprint) is "outside" and never filled.
//
// The test needs the whole raster's connectivity while ingest streams strips, so the mask is one
// bit per sample for the whole grid (W x H / 8 bytes: 128 MiB at kMaxIngestSamples), set row by
// row as the strips are read, then flooded once from the edges with a scanline fill whose stack
// holds one entry per void run on the flood's front.
#include <cstdint>
#include <vector>

namespace voxel::ingest_detail {

class EnclosedVoids {
 public:
  EnclosedVoids(int width, int height);
  void mark_void(int c, int r) { bits_[index(c, r) >> 6] |= std::uint64_t(1) << (index(c, r) & 63); }
  // Clears every void 4-connected to the raster's edge; afterwards a set bit is an enclosed void.
  // A periodic map has no edge (its sides wrap), so it keeps every void: do not call this then.
  void clear_outside();
  bool enclosed(int c, int r) const { return (bits_[index(c, r) >> 6] >> (index(c, r) & 63)) & 1; }
  // True when any sample of rows [y0, y1) is an enclosed void.
  bool any_in_rows(int y0, int y1) const;
  std::int64_t count() const;

 private:
  std::size_t index(int c, int r) const { return std::size_t(r) * std::size_t(width_) + std::size_t(c); }
  void clear(int c, int r) { bits_[index(c, r) >> 6] &= ~(std::uint64_t(1) << (index(c, r) & 63)); }
  int width_, height_;
  std::vector<std::uint64_t> bits_;
};

}  // namespace voxel::ingest_detail
