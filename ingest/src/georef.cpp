// GeoRef: WGS 84 lon/lat <-> level-0 cells through the dataset CRS (GDAL/OGR) and geotransform.
//
// Axis order: every OGRSpatialReference here uses OAMS_TRADITIONAL_GIS_ORDER, so geographic
// coordinates are (lon, lat) and projected ones (easting, northing) whatever the EPSG axis order.
//
// Convergence is computed numerically from the CRS itself (not from a UTM formula), so it holds
// for any projection GDAL knows and for rotated or flipped geotransforms: the point and a point a
// small step north (1e-4 degree, about 11 m; a central difference, shifted inside [-90, 90] at the
// poles) are projected to cells, and the angle of that cell vector from grid north (-y) is the
// answer. The finite-difference error is O(step^2) in the central difference: below 1e-7 degree for
// UTM; tests check it against GeographicLib's TransverseMercator gamma.
#include "voxel/ingest/georef.hpp"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <string>

#include <cpl_error.h>
#include <gdal.h>
#include <ogr_spatialref.h>

#include "voxel/core/error.hpp"

namespace voxel {

namespace {

std::array<double, 6> invert_geotransform(const std::array<double, 6>& gt) {
  std::array<double, 6> inv{};
  if (!GDALInvGeoTransform(const_cast<double*>(gt.data()), inv.data()))
    throw Error("manifest.geotransform", "is not invertible (zero determinant)");
  return inv;
}

double wrap_lon(double lon) {
  double w = std::fmod(lon + 180.0, 360.0);
  if (w < 0) w += 360.0;
  return w - 180.0;
}

// What PROJ builds: the parsed CRS and the transformations (the first one in a process opens PROJ's
// database, tens of milliseconds: docs/scale.md). Built on the first call that needs it.
struct Projection {
  OGRSpatialReference crs, wgs84;
  std::unique_ptr<OGRCoordinateTransformation> to_crs, to_wgs84;
  bool geographic = false;
  int epsg = 0;
};

std::atomic<std::uint64_t> g_projections_built{0};

Projection build_projection(const std::string& wkt, int epsg) {
  Projection p;
  // WKT, PROJJSON or "EPSG:n"; the limitations forbid reading files or the network.
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const OGRErr parsed = p.crs.SetFromUserInput(wkt.c_str(), OGRSpatialReference::SET_FROM_USER_INPUT_LIMITATIONS);
  CPLPopErrorHandler();
  g_projections_built.fetch_add(1, std::memory_order_relaxed);
  if (parsed != OGRERR_NONE) throw Error("manifest.crs", "WKT cannot be parsed by GDAL/OGR: " + wkt.substr(0, 80));
  p.crs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  p.wgs84.SetWellKnownGeogCS("WGS84");
  p.wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  p.to_crs.reset(OGRCreateCoordinateTransformation(&p.wgs84, &p.crs));
  p.to_wgs84.reset(OGRCreateCoordinateTransformation(&p.crs, &p.wgs84));
  if (!p.to_crs || !p.to_wgs84) throw Error("manifest.crs", "no coordinate transformation between WGS 84 and this CRS");
  p.geographic = p.crs.IsGeographic();
  p.epsg = epsg;
  if (p.epsg == 0) {
    OGRSpatialReference probe(p.crs);
    probe.AutoIdentifyEPSG();
    const char* code = probe.GetAuthorityCode(nullptr);
    const char* name = probe.GetAuthorityName(nullptr);
    if (code && name && std::string(name) == "EPSG") p.epsg = std::atoi(code);
  }
  return p;
}

}  // namespace

struct GeoRef::Impl {
  std::string wkt;
  std::array<double, 6> gt{}, inv{};
  int width = 0, height = 0;
  int epsg = 0;                          // as given (0: identified from the CRS when built)
  std::optional<double> earth_radius_m;  // the manifest's crs.earth_radius_m, when it has one
  // OGRCoordinateTransformation objects are not thread-safe; the server calls from many threads.
  // The mutex also guards building `projection`.
  mutable std::mutex mutex;
  mutable std::unique_ptr<Projection> projection;

  // The projection, built now if it is not yet; caller holds the mutex. Throws Error("manifest.crs")
  // on every call while the CRS is unusable.
  const Projection& projection_locked() const {
    if (!projection) projection = std::make_unique<Projection>(build_projection(wkt, epsg));
    return *projection;
  }

  // Cell coordinates of (lon, lat); caller holds the mutex.
  std::array<double, 2> to_cells_locked(double lon, double lat) const {
    const Projection& p = projection_locked();
    double x = lon, y = lat;
    if (!p.to_crs->Transform(1, &x, &y))
      throw Error("lon", "point (" + std::to_string(lon) + ", " + std::to_string(lat) +
                             ") cannot be transformed to the dataset CRS");
    if (p.geographic) {
      // A geographic dataset may extend past +-180 (antimeridian): take the longitude branch
      // nearest the dataset centre.
      const double centre_lon = gt[0] + gt[1] * width / 2.0 + gt[2] * height / 2.0;
      x += 360.0 * std::round((centre_lon - x) / 360.0);
    }
    return {inv[0] + inv[1] * x + inv[2] * y, inv[3] + inv[4] * x + inv[5] * y};
  }
};

GeoRef::GeoRef(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GeoRef::~GeoRef() = default;
GeoRef::GeoRef(GeoRef&&) noexcept = default;
GeoRef& GeoRef::operator=(GeoRef&&) noexcept = default;

std::optional<GeoRef> GeoRef::from_manifest(const Manifest& manifest) {
  const auto& extra = manifest.extra;
  if (!extra.contains("crs") || !extra.contains("geotransform")) return std::nullopt;
  const auto& crs = extra["crs"];
  if (!crs.is_object() || !crs.contains("wkt") || !crs["wkt"].is_string() || crs["wkt"].get<std::string>().empty())
    return std::nullopt;
  const auto& gtj = extra["geotransform"];
  if (!gtj.is_array() || gtj.size() != 6)
    throw Error("manifest.geotransform", "must be an array of 6 numbers [x0, dx, rx, y0, ry, dy]");
  std::array<double, 6> gt{};
  for (int k = 0; k < 6; ++k) {
    if (!gtj[k].is_number()) throw Error("manifest.geotransform", "element " + std::to_string(k) + " is not a number");
    gt[k] = gtj[k].get<double>();
  }
  int epsg = 0;
  if (crs.contains("epsg") && crs["epsg"].is_number_integer()) epsg = crs["epsg"].get<int>();
  auto impl = std::make_unique<Impl>();
  impl->wkt = crs["wkt"].get<std::string>();
  impl->gt = gt;
  impl->inv = invert_geotransform(gt);
  impl->width = manifest.width;
  impl->height = manifest.height;
  impl->epsg = epsg;
  if (crs.contains("earth_radius_m")) {
    const auto& r = crs["earth_radius_m"];
    if (!r.is_number() || !std::isfinite(r.get<double>()) || r.get<double>() <= 0)
      throw Error("manifest.crs.earth_radius_m", "must be a radius > 0 metres");
    impl->earth_radius_m = r.get<double>();
  }
  return GeoRef(std::move(impl));  // the CRS is parsed on first use (projection_locked)
}

GeoRef GeoRef::make(const std::string& wkt, const std::array<double, 6>& gt, int width, int height, int epsg) {
  auto impl = std::make_unique<Impl>();
  impl->wkt = wkt;
  impl->epsg = epsg;
  impl->projection = std::make_unique<Projection>(build_projection(wkt, epsg));  // now: make validates
  impl->gt = gt;
  impl->inv = invert_geotransform(gt);
  impl->width = width;
  impl->height = height;
  return GeoRef(std::move(impl));
}

void GeoRef::check() const {
  std::lock_guard lock(impl_->mutex);
  (void)impl_->projection_locked();
}

bool GeoRef::earth_radius_known() const { return impl_->earth_radius_m.has_value(); }

std::uint64_t GeoRef::projections_built() { return g_projections_built.load(std::memory_order_relaxed); }

double GeoRef::earth_radius_m() const {
  if (impl_->earth_radius_m) return *impl_->earth_radius_m;
  const auto lonlat = cells_to_lonlat(impl_->width / 2.0, impl_->height / 2.0);
  double a, inv_f;
  {
    std::lock_guard lock(impl_->mutex);
    const Projection& p = impl_->projection_locked();
    a = p.crs.GetSemiMajor(nullptr);
    inv_f = p.crs.GetInvFlattening(nullptr);
  }
  const double f = inv_f > 0 ? 1 / inv_f : 0, e2 = f * (2 - f);
  const double s = std::sin(lonlat[1] * std::numbers::pi / 180), w = 1 - e2 * s * s;
  return a * std::sqrt(1 - e2) / w;  // sqrt(M N), M = a (1 - e2) / w^1.5, N = a / w^0.5
}

std::array<double, 2> GeoRef::lonlat_to_cells(double lon, double lat) const {
  if (!std::isfinite(lat) || lat < -90 || lat > 90)
    throw Error("lat", std::to_string(lat) + " is outside [-90, 90] degrees");
  if (!std::isfinite(lon)) throw Error("lon", "is not a finite number");
  std::lock_guard lock(impl_->mutex);
  return impl_->to_cells_locked(wrap_lon(lon), lat);
}

std::array<double, 2> GeoRef::cells_to_lonlat(double x, double y) const {
  if (!std::isfinite(x) || !std::isfinite(y)) throw Error("cells", "coordinates are not finite");
  const auto& gt = impl_->gt;
  double e = gt[0] + gt[1] * x + gt[2] * y;
  double n = gt[3] + gt[4] * x + gt[5] * y;
  std::lock_guard lock(impl_->mutex);
  if (!impl_->projection_locked().to_wgs84->Transform(1, &e, &n))
    throw Error("cells", "cell (" + std::to_string(x) + ", " + std::to_string(y) + ") cannot be transformed to WGS 84");
  return {wrap_lon(e), n};
}

double GeoRef::convergence_deg(double lon, double lat) const {
  if (!std::isfinite(lat) || lat < -90 || lat > 90)
    throw Error("lat", std::to_string(lat) + " is outside [-90, 90] degrees");
  if (!std::isfinite(lon)) throw Error("lon", "is not a finite number");
  constexpr double kStep = 1e-4;  // degrees of latitude
  const double lat_lo = std::max(-90.0, std::min(lat - kStep, 90.0 - 2 * kStep));
  const double lat_hi = lat_lo + 2 * kStep;
  std::lock_guard lock(impl_->mutex);
  const double wl = wrap_lon(lon);
  const auto a = impl_->to_cells_locked(wl, lat_lo);
  const auto b = impl_->to_cells_locked(wl, lat_hi);
  const double dc = b[0] - a[0], dr = b[1] - a[1];
  // True north's grid heading (clockwise from -y) is atan2(dc, -dr); gamma is its negative.
  return -std::atan2(dc, -dr) * 180.0 / std::numbers::pi;
}

bool GeoRef::geographic() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->projection_locked().geographic;
}

int GeoRef::epsg() const {
  if (impl_->epsg != 0) return impl_->epsg;
  std::lock_guard lock(impl_->mutex);
  return impl_->projection_locked().epsg;
}

}  // namespace voxel
