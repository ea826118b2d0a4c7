#pragma once
// Small RAII and error helpers around GDAL's C API.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gdal.h>
#include <ogr_srs_api.h>

namespace voxel::ingest_detail {

// Registers GDAL drivers once and silences GDAL's own stderr messages (the library reports
// through voxel::Error instead; the last GDAL message is appended to those errors).
void ensure_gdal();
std::string last_gdal_error();

struct DatasetCloser {
  void operator()(GDALDatasetH ds) const {
    if (ds) GDALClose(ds);
  }
};
using DatasetPtr = std::unique_ptr<std::remove_pointer_t<GDALDatasetH>, DatasetCloser>;

// The name GDAL opens for an input as the user wrote it: an http:// or https:// URL is read
// through /vsicurl/ (as GDAL's utilities do); anything else (a file, /vsicurl/, /vsis3/,
// /vsigs/, /vsiaz/, /vsizip/..., a driver's own syntax) is handed over as it is.
std::string gdal_path(const std::string& input);
// True when GDAL, not the local file system, resolves the input (a /vsi path other than
// /vsimem/, or a URL): no local existence check, no local hash of its bytes.
bool is_remote_path(const std::string& input);

// Opens a raster read-only; throws Error(path, ...) naming the input as given and GDAL's message
// when it is missing, unreachable or not a raster, or a VRT with a source outside its folder
// (vrt_sources.hpp).
DatasetPtr open_raster(const std::string& path);

// GDAL configuration options (`--config KEY VALUE`, as GDAL's utilities take them) set with
// CPLSetConfigOption for the life of the object, so that every thread GDAL reads with sees them;
// the previous values come back at destruction. Throws Error("--config") for an empty key.
class GdalConfigScope {
 public:
  explicit GdalConfigScope(const std::vector<std::pair<std::string, std::string>>& options);
  ~GdalConfigScope();
  GdalConfigScope(const GdalConfigScope&) = delete;
  GdalConfigScope& operator=(const GdalConfigScope&) = delete;

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> previous_;
};

// WKT2 of an SRS; "" for null.
std::string srs_wkt(OGRSpatialReferenceH srs);
// EPSG code of an SRS (after AutoIdentifyEPSG), 0 when none.
int srs_epsg(OGRSpatialReferenceH srs);

// The EPSG codes of a compound CRS's parts (e.g. 26913 and 8228 for NAD83 / UTM 13N + NAVD88
// height (ft)); both 0 for a CRS that is not compound, either 0 when that part has no code.
struct CompoundCodes {
  int horizontal = 0, vertical = 0;
};
CompoundCodes compound_epsg(OGRSpatialReferenceH srs);

}  // namespace voxel::ingest_detail
