#pragma once
// From request parameters to the renderer's camera on one dataset: geographic positions through
// the dataset's GeoRef, true headings turned into grid headings by the grid convergence
// (grid heading = true heading - gamma), altitudes from metres to cells, agl added to the ground.
#include "catalog.hpp"
#include "render_request.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/render.hpp"

namespace voxel::server {

struct ResolvedView {
  Camera camera;
  Scene scene;
  double convergence_deg = 0;  // gamma applied to the heading (0 in cell mode)
  double ground_cells = 0;     // terrain height under the camera when alt_ref=agl, else 0
};

// Throws HttpError(400) naming lat/lon/x/alt_ref when the position cannot be used. Values the
// request leaves to the dataset's suggested camera (RenderRequest::suggested_position/alt) come
// from suggested_camera(), its distance capped at max_distance (the server's limit).
ResolvedView resolve_view(const RenderRequest& request, const DatasetEntry& dataset, double max_distance);

}  // namespace voxel::server
