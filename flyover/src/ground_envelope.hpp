#pragma once
// A smooth upper envelope of the ground along a path, for terrain clearance and agl altitudes.
//
// Why it is safe: for each short piece of the densely sampled path, the largest height sample of
// every bilinear patch its (padded) bounding box touches bounds the bilinear surface there from
// above (bilinear values are convex combinations of the four corners). A running maximum over a
// window of +-W (arc length) followed by a moving mean over the same window keeps that bound at
// every sample (each value averaged is a maximum over a window containing the sample), and
// linear interpolation between samples keeps it between them. Two moving means of +-W/2 (a
// triangular kernel of reach W, still inside the maximum's window) make the envelope smooth:
// its slope changes continuously and is at most (range of heights) / W per cell of path.
// The same kernel over the ground itself gives the smoothed ground that agl altitudes are above.
#include <vector>

#include "voxel/render/terrain.hpp"

namespace voxel::flyover {

// Largest level-0 ground height (cells, with exaggeration) over axis-aligned boxes of the map.
// Periodic maps wrap; off a non-periodic map the ground is the dataset's base (map_min: the
// renderer draws nothing there, the map's walls stand on that base). Not thread-safe.
// Cost: at most kMaxBoxSamples sample reads per box; a larger box (or one with non-finite
// corners) answers the whole map's maximum, which bounds every box.
class GroundBound {
 public:
  static constexpr int kMaxBoxSamples = 64;
  GroundBound(const Terrain& terrain, double exaggeration);
  double max_over_box(double x0, double y0, double x1, double y1);
  double map_max() const;
  double map_min() const;
  const Terrain& terrain() const { return terrain_; }
  double exaggeration() const { return exaggeration_; }

 private:
  double code_to_cells(double code) const;
  int sample_code(long long i, long long j);
  const Terrain& terrain_;
  TerrainInfo info_;
  double exaggeration_;
  std::vector<std::shared_ptr<const Tile>> recent_;  // small cache: tiles near the path
  std::vector<long long> recent_key_;
};

struct GroundEnvelope {
  double t0 = 0, t1 = 0;      // seconds; samples are uniform in time over [t0, t1]
  std::vector<double> value;  // cells, at each sample: the upper envelope (never below the ground)
  std::vector<double> mean;   // cells: the ground smoothed by the same kernel (what agl is above)
  double at(double t) const { return interpolate(value, t); }  // linear between samples
  double mean_at(double t) const { return interpolate(mean, t); }
  double interpolate(const std::vector<double>& v, double t) const;  // clamped outside [t0, t1]
};

// xy: the path's horizontal position (cells) at n >= 2 times uniform over [t0, t1].
// window_cells: half-width W of the smoothing window in horizontal cells along the path (0: none).
GroundEnvelope ground_envelope(const std::vector<std::array<double, 2>>& xy, double t0, double t1, double window_cells,
                               GroundBound& bound);

}  // namespace voxel::flyover
