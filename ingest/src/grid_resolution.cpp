#include "grid_resolution.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <gdal_alg.h>
#include <ogr_srs_api.h>

#include "gdal_util.hpp"

namespace voxel::ingest_detail {

std::array<double, 2> GridResolution::refinement() const {
  if (!cell) return {1, 1};
  return {base_cell[0] / (*cell)[0], base_cell[1] / (*cell)[1]};
}

nlohmann::json GridResolution::to_json() const {
  const auto r = refinement();
  nlohmann::json j = {{"resolution_source", source},
                      {"capped", capped},
                      {"dem_cell", base_cell},
                      {"samples_per_dem_sample", r},
                      {"height_resampling", finer() ? "cubic" : "as georeferencing.resampling"}};
  if (imagery_cell[0] > 0) j["imagery_cell"] = imagery_cell;
  return j;
}

std::string GridResolution::notice() const {
  if (!capped) return {};
  std::ostringstream s;
  s << "--resolution imagery: the imagery's cell " << imagery_cell[0] << " x " << imagery_cell[1] << " is finer than "
    << kMaxRefinement << "x the DEM's samples per axis; the grid is capped at " << (*cell)[0] << " x " << (*cell)[1]
    << " (pass --resolution METRES for a finer one)";
  return s.str();
}

namespace {

// The cell of one imagery file in `target_wkt`, or nothing when GDAL cannot place it.
std::optional<std::array<double, 2>> imagery_cell(const std::string& path, const std::string& target_wkt) {
  DatasetPtr ds = open_raster(path);
  double gt[6];
  OGRSpatialReferenceH srs = GDALGetSpatialRef(ds.get());
  if (GDALGetGeoTransform(ds.get(), gt) != CE_None || !srs) return std::nullopt;
  OGRSpatialReferenceH target = OSRNewSpatialReference(nullptr);
  const bool same = OSRSetFromUserInput(target, target_wkt.c_str()) == OGRERR_NONE && OSRIsSame(srs, target);
  OSRDestroySpatialReference(target);
  if (same && gt[2] == 0 && gt[4] == 0) return std::array<double, 2>{std::abs(gt[1]), std::abs(gt[5])};
  // Another CRS (or a rotated grid): the cell GDAL's warper would choose to keep its pixel count.
  const std::string dst = "DST_SRS=" + target_wkt;
  char* opts[] = {const_cast<char*>(dst.c_str()), nullptr};
  void* t = GDALCreateGenImgProjTransformer2(ds.get(), nullptr, opts);
  if (!t) return std::nullopt;
  double out[6];
  int px = 0, py = 0;
  const CPLErr err = GDALSuggestedWarpOutput(ds.get(), GDALGenImgProjTransform, t, out, &px, &py);
  GDALDestroyGenImgProjTransformer(t);
  if (err != CE_None) return std::nullopt;
  return std::array<double, 2>{std::abs(out[1]), std::abs(out[5])};
}

}  // namespace

std::array<double, 2> finest_imagery_cell(const std::vector<std::string>& paths, const std::string& target_wkt) {
  std::array<double, 2> best{0, 0};
  for (const auto& p : paths)
    if (auto c = imagery_cell(p, target_wkt))
      for (int a = 0; a < 2; ++a)
        if (best[a] == 0 || (*c)[a] < best[a]) best[a] = (*c)[a];
  return best;
}

GridResolution choose_resolution(const IngestOptions& o, const std::array<double, 2>& base_cell,
                                 const std::string& target_wkt) {
  GridResolution r;
  r.base_cell = base_cell;
  if (o.resolution) {
    r.source = "metres";
    r.cell = std::array<double, 2>{*o.resolution, *o.resolution};
    return r;
  }
  if (o.grid_from == GridFrom::dem || !drapes_imagery(o) || target_wkt.empty()) return r;
  r.imagery_cell = finest_imagery_cell(o.imagery, target_wkt);
  if (r.imagery_cell[0] <= 0 || r.imagery_cell[1] <= 0) return r;
  // Finer only: imagery coarser than the DEM on an axis leaves that axis at the DEM's cell. A
  // relative margin keeps imagery on the DEM's own grid (rounding in the CRS) at that grid.
  std::array<double, 2> cell = base_cell;
  for (int a = 0; a < 2; ++a) {
    if (r.imagery_cell[a] >= base_cell[a] * (1 - 1e-9)) continue;
    const double floor_cell = base_cell[a] / kMaxRefinement;
    r.capped = r.capped || r.imagery_cell[a] < floor_cell * (1 - 1e-9);
    cell[a] = std::max(r.imagery_cell[a], floor_cell);
  }
  if (cell != base_cell) {
    r.source = "imagery";
    r.cell = cell;
  }
  return r;
}

int fill_distance_on_grid(int fill_distance, const GridResolution& r) {
  if (fill_distance <= 0) return 0;
  const auto k = r.refinement();
  const double samples = std::ceil(fill_distance * std::max(k[0], k[1]) - 1e-9);
  return int(std::clamp(samples, 1.0, 1e9));
}

}  // namespace voxel::ingest_detail
