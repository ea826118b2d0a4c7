#include "source_entry.hpp"

#include <filesystem>

#include "gdal_util.hpp"
#include "sha256.hpp"

namespace voxel::ingest_detail {

nlohmann::json source_entry(const std::string& path, const char* role) {
  nlohmann::json j = {{"file", std::filesystem::path(path).filename().string()}, {"path", path}, {"role", role}};
  std::error_code ec;
  if (is_remote_path(path) || !std::filesystem::is_regular_file(path, ec))
    j["gdal_path"] = gdal_path(path);
  else
    j["sha256"] = sha256_file(path);
  return j;
}

}  // namespace voxel::ingest_detail
