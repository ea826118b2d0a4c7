#pragma once
// The one default camera of a dataset: what `voxel render` without a position, GET /v1/render
// without x/y/alt and the viewer's first frame show, and what a dataset description lists as
// `suggested_camera` (docs/api.md). It frames the terrain as a person would: from just inside
// the south-west corner, heading north-east (the 90-degree view then spans the map's quadrant:
// every column runs over the map until its north or east edge), pitched down so that the map's
// far edges project well below the horizon: at the default view size, on flat ground at the
// lowest height (a lower bound: relief only raises what a column shows), terrain fills at least
// kSuggestedFill of the frame. Computed from the dataset's size and height range alone (cheap:
// no tile is read).
#include "voxel/render/camera.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel {

inline constexpr double kSuggestedFill = 0.7;

struct SuggestedCamera {
  double x = 0, y = 0;  // cells
  double alt_m = 0;     // metres above the datum
  double heading_deg = 0, pitch_deg = 0;
  double distance = 0;  // cells: to the far corner
};

// For a view of `view.width` x `view.height` at `view.fov_deg` (Camera{}'s by default).
SuggestedCamera suggested_camera(const TerrainInfo& info, const Camera& view = Camera{});

// The lower bound above: the fraction of the frame's pixels that show flat ground at min_m inside
// the map for camera `c` (heading 45, from the corner as suggested_camera places it).
double suggested_fill_bound(const TerrainInfo& info, const Camera& c);

}  // namespace voxel
