#pragma once
// GET /v1/render's overlay parameters (issue 29): label (repeatable, TEXT@LAT,LON), north_arrow,
// scale_bar, title; checked by the parameter table's rows before any dataset is opened, turned
// into an overlay::Spec on the dataset (its GeoRef) after the camera is known.
#include <string>
#include <vector>

#include "catalog.hpp"
#include "query.hpp"
#include "voxel/overlay/label_text.hpp"
#include "voxel/overlay/overlay.hpp"

namespace voxel::server {

struct OverlayRequest {
  std::vector<overlay::GeoLabel> labels;
  bool north_arrow = false, scale_bar = false;
  std::string title;
  bool any() const { return !labels.empty() || north_arrow || scale_bar || !title.empty(); }
  std::string canonical() const;  // "" when there are none (ETags of plain renders unchanged)
};

// Throws HttpError(400) naming label, north_arrow, scale_bar or title.
OverlayRequest read_overlay_request(QueryReader& q);

// Labels into cells through the dataset's GeoRef (HttpError 400 "label" on a dataset without one
// or a point its CRS cannot take), the convergence at the camera for the arrow.
overlay::Spec overlay_spec(const OverlayRequest& r, const DatasetEntry& dataset, const Camera& camera,
                           const std::string& font);

}  // namespace voxel::server
