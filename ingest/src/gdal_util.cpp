#include "gdal_util.hpp"

#include <filesystem>
#include <mutex>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <ogr_spatialref.h>

#include "voxel/core/error.hpp"
#include "vrt_sources.hpp"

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

namespace {
bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }
}  // namespace

std::string gdal_path(const std::string& input) {
  if (starts_with(input, "http://") || starts_with(input, "https://")) return "/vsicurl/" + input;
  return input;
}

bool is_remote_path(const std::string& input) {
  const std::string p = gdal_path(input);
  return starts_with(p, "/vsi") && !starts_with(p, "/vsimem/");
}

DatasetPtr open_raster(const std::string& path) {
  ensure_gdal();
  const std::string name = gdal_path(path);
  const bool local = !starts_with(name, "/vsi");
  std::error_code ec;
  if (local && std::filesystem::is_directory(path, ec)) throw Error(path, "is a folder, not a raster file");
  CPLErrorReset();
  DatasetPtr ds(
      GDALOpenEx(name.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR, nullptr, nullptr, nullptr));
  if (!ds) {
    // A local name GDAL cannot open and that is no file is most likely a typo: say so first.
    if (local && !std::filesystem::exists(path, ec)) throw Error(path, "does not exist" + last_gdal_error());
    if (!local) {
      const std::string why = last_gdal_error();
      throw Error(path, "cannot be opened through " + name.substr(0, name.find('/', 1) + 1) +
                            (why.empty() ? " (GDAL gave no reason: missing, unreachable or not a raster)" : why));
    }
    throw Error(path, "is not a raster GDAL can read" + last_gdal_error());
  }
  if (GDALGetRasterCount(ds.get()) < 1) throw Error(path, "has no raster band");
  check_vrt_sources(ds.get(), path);
  return ds;
}

GdalConfigScope::GdalConfigScope(const std::vector<std::pair<std::string, std::string>>& options) {
  for (const auto& [key, value] : options)
    if (key.empty()) throw Error("--config", "an option name is empty (--config KEY VALUE)");
  for (const auto& [key, value] : options) {
    const char* old = CPLGetConfigOption(key.c_str(), nullptr);
    previous_.emplace_back(key, old ? std::optional<std::string>(old) : std::nullopt);
    CPLSetConfigOption(key.c_str(), value.c_str());
  }
}

GdalConfigScope::~GdalConfigScope() {
  // Reverse order, so that a key given twice gets its first previous value back.
  for (auto it = previous_.rbegin(); it != previous_.rend(); ++it)
    CPLSetConfigOption(it->first.c_str(), it->second ? it->second->c_str() : nullptr);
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

CompoundCodes compound_epsg(OGRSpatialReferenceH srs) {
  if (!srs || !OSRIsCompound(srs)) return {};
  const auto* s = OGRSpatialReference::FromHandle(srs);
  OGRSpatialReference horizontal(*s);
  horizontal.StripVertical();
  CompoundCodes codes;
  codes.horizontal = srs_epsg(OGRSpatialReference::ToHandle(&horizontal));
  const char* authority = s->GetAuthorityName("VERT_CS");
  const char* code = s->GetAuthorityCode("VERT_CS");
  if (authority && code && std::string(authority) == "EPSG") codes.vertical = std::atoi(code);
  return codes;
}

}  // namespace voxel::ingest_detail
