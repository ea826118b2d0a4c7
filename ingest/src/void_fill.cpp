#include "void_fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gdal_alg.h>

#include "gdal_util.hpp"
#include "voxel/error.hpp"

namespace voxel::ingest_detail {

namespace {

// A MEM dataset whose single band is the caller's buffer (no copy).
DatasetPtr wrap_in_mem(void* data, int w, int h, GDALDataType type) {
  GDALDriverH mem = GDALGetDriverByName("MEM");
  DatasetPtr ds(GDALCreate(mem, "", w, h, 0, type, nullptr));
  if (!ds) throw Error("ingest", "cannot create a GDAL MEM dataset" + last_gdal_error());
  char pointer[64];
  std::snprintf(pointer, sizeof pointer, "DATAPOINTER=%p", data);
  const char* options[] = {pointer, nullptr};
  if (GDALAddBand(ds.get(), type, const_cast<char**>(options)) != CE_None)
    throw Error("ingest", "cannot wrap a buffer in a GDAL MEM band" + last_gdal_error());
  return ds;
}

}  // namespace

std::int64_t fill_voids(Raster<float>& z) {
  Raster<std::uint8_t> valid(z.width, z.height);
  std::int64_t voids = 0;
  double sum = 0;
  for (std::size_t k = 0; k < z.v.size(); ++k) {
    const bool ok = !std::isnan(z.v[k]);
    valid.v[k] = ok ? 255 : 0;
    if (ok) sum += z.v[k];
    else ++voids;
  }
  if (voids == 0) return 0;
  const double mean = sum / double(z.v.size() - std::size_t(voids));
  ensure_gdal();
  auto zds = wrap_in_mem(z.v.data(), z.width, z.height, GDT_Float32);
  auto mds = wrap_in_mem(valid.v.data(), z.width, z.height, GDT_Byte);
  const double search = double(std::max(z.width, z.height)) * 1.5;
  if (GDALFillNodata(GDALGetRasterBand(zds.get(), 1), GDALGetRasterBand(mds.get(), 1), search, 0, 0,
                     nullptr, nullptr, nullptr) != CE_None)
    throw Error("ingest", "filling voids failed" + last_gdal_error());
  for (float& v : z.v)
    if (std::isnan(v)) v = float(mean);
  return voids;
}

}  // namespace voxel::ingest_detail
