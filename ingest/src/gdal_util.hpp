#pragma once
// Small RAII and error helpers around GDAL's C API.
#include <memory>
#include <string>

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

// Opens a raster read-only; throws Error(path, ...) when missing or not a raster.
DatasetPtr open_raster(const std::string& path);

// WKT2 of an SRS; "" for null.
std::string srs_wkt(OGRSpatialReferenceH srs);
// EPSG code of an SRS (after AutoIdentifyEPSG), 0 when none.
int srs_epsg(OGRSpatialReferenceH srs);

}  // namespace voxel::ingest_detail
