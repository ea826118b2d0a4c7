#pragma once
// The manifest's record of one input (`sources[]`).
#include <string>

#include <nlohmann/json.hpp>

namespace voxel::ingest_detail {

// {"file", "path", "role", "sha256"} for a local file (path as given). Any other input (a URL, a
// /vsi path, a driver's own syntax such as GTIFF_DIR:2:f.tif) gets "gdal_path" (what GDAL
// opened) instead of "sha256": hashing a remote file would download it whole, where ingest reads
// only the ranges it needs.
nlohmann::json source_entry(const std::string& path, const char* role);

}  // namespace voxel::ingest_detail
