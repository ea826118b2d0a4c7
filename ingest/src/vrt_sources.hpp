#pragma once
// VRT inputs may come from users of a shared service (issue 31): a VRT names its sources, and a
// VRTRawRasterBand reads any file's bytes as pixels. Unless the ingest allows them
// (IngestOptions::allow_vrt_sources, --allow-vrt-sources), inputs are opened with raw raster bands
// and Python pixel functions disabled (vrt_gdal_options) and a VRT's sources, nested VRTs' too,
// must lie in the input VRT's own folder (no symlink out, no /vsi path unless the VRT is one).
#include <string>
#include <utility>
#include <vector>

#include <gdal.h>

namespace voxel::ingest_detail {

// The GDAL configuration option that carries the policy to open_raster: "folder" (the default
// when unset) or "any" (the ingest set it from allow_vrt_sources).
inline constexpr const char* kVrtSourcesOption = "VOXEL_VRT_SOURCES";

// The GDAL options an ingest runs with (before the user's --config ones).
std::vector<std::pair<std::string, std::string>> vrt_gdal_options(bool allow_vrt_sources);

// Throws Error(path, ...) naming the first source of the VRT `ds` (opened from `path`) outside
// its folder, unless the policy option is "any". Not a VRT: nothing.
void check_vrt_sources(GDALDatasetH ds, const std::string& path);

}  // namespace voxel::ingest_detail
