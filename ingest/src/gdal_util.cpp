#include "gdal_util.hpp"

#include <filesystem>
#include <mutex>

#include <cpl_error.h>
#include <ogr_spatialref.h>

#include "voxel/core/error.hpp"

namespace voxel::ingest_detail {

void ensure_gdal() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

std::string last_gdal_error() {
  const char* msg = CPLGetLastErrorMsg();
  return msg && *msg ? std::string(" (GDAL: ") + msg + ")" : std::string();
}

DatasetPtr open_raster(const std::string& path) {
  ensure_gdal();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(path, "does not exist");
  if (std::filesystem::is_directory(path, ec)) throw Error(path, "is a folder, not a raster file");
  CPLErrorReset();
  DatasetPtr ds(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR, nullptr, nullptr, nullptr));
  if (!ds) throw Error(path, "is not a raster GDAL can read" + last_gdal_error());
  if (GDALGetRasterCount(ds.get()) < 1) throw Error(path, "has no raster band");
  return ds;
}

std::string srs_wkt(OGRSpatialReferenceH srs) {
  if (!srs) return {};
  char* wkt = nullptr;
  const char* options[] = {"FORMAT=WKT2_2019", nullptr};
  OSRExportToWktEx(srs, &wkt, options);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

int srs_epsg(OGRSpatialReferenceH srs) {
  if (!srs) return 0;
  OGRSpatialReference probe(*OGRSpatialReference::FromHandle(srs));
  const char* name = probe.GetAuthorityName(nullptr);
  if (!name) {
    probe.AutoIdentifyEPSG();
    name = probe.GetAuthorityName(nullptr);
  }
  const char* code = probe.GetAuthorityCode(nullptr);
  if (name && code && std::string(name) == "EPSG") return std::atoi(code);
  return 0;
}

}  // namespace voxel::ingest_detail
