// The GeoTIFF ingest entry: any bytes as a DEM file, ingested into a temporary dataset. GDAL's
// own parsing is GDAL's to fuzz; inputs GDAL opens are kept small (<= 256 x 256) so that each run
// is quick, and what the project does with them (georeferencing, no-data, warping, tiling, the
// manifest) is what is exercised.
#include <gdal_priv.h>

#include <cstdint>
#include <filesystem>

#include "fuzz_input_file.hpp"
#include "voxel/core/error.hpp"
#include "voxel/ingest/ingest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path out_root = [] {
    GDALAllRegister();
    CPLSetErrorHandler(CPLQuietErrorHandler);
    auto p = std::filesystem::temp_directory_path() / ("voxel_fuzz_ingest_" + std::to_string(getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  voxel::fuzz::InputFile file(data, size);
  {
    GDALDatasetH ds = GDALOpen(file.path().c_str(), GA_ReadOnly);
    if (!ds) return 0;
    const bool small = GDALGetRasterXSize(ds) <= 256 && GDALGetRasterYSize(ds) <= 256 && GDALGetRasterCount(ds) >= 1;
    GDALClose(ds);
    if (!small) return 0;
  }
  voxel::IngestOptions o{.dem = file.path(), .out = (out_root / "ds").string(), .tile = 64, .force = true};
  try {
    (void)voxel::ingest(o);
  } catch (const voxel::Error&) {
  }
  std::error_code ec;
  std::filesystem::remove_all(out_root / "ds", ec);
  return 0;
}
