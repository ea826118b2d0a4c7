#pragma once
// voxel render's overlay flags (issue 29): --label, --labels, --north-arrow, --scale-bar, --title,
// --font. Their own block beside the camera flags (ViewFlags): they act after the render.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "voxel/ingest/georef.hpp"
#include "voxel/overlay/overlay.hpp"

namespace voxel {

struct OverlayFlags {
  std::vector<std::string> labels;  // "TEXT@LAT,LON"
  std::string labels_file;          // GeoJSON points with a "name"
  bool north_arrow = false, scale_bar = false;
  std::optional<std::string> title;  // given: checked (an empty title is refused, as over HTTP)
  std::string font = overlay::kDefaultFont;

  // The flags as given: --north-arrow=VALUE takes the table's true/false only (CLI11 alone would
  // also take 1, yes, on...).
  CLI::Option *north_arrow_option = nullptr, *scale_bar_option = nullptr;

  void add_to(CLI::App& cmd);
  // The texts and coordinates checked (Error naming the flag), the font opened; lat/lon turned
  // into cells through the dataset's georeference, the convergence taken at the camera.
  overlay::Spec spec(const std::optional<GeoRef>& geo, const Camera& camera) const;
};

}  // namespace voxel
