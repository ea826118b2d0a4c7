// Resolving a spec against a terrain and evaluating the camera at any time.
#include "camera_path.hpp"

#include <algorithm>
#include <cmath>

#include "voxel/core/angles.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/render.hpp"

namespace voxel::flyover {

namespace {

double wrap360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  return w >= 360.0 ? 0.0 : w;
}

// Headings of consecutive keyframes unwrapped so each turn takes the short way (350 -> 10 is +20).
std::vector<double> unwrap_degrees(std::vector<double> v) {
  for (std::size_t i = 1; i < v.size(); ++i) {
    double d = std::fmod(v[i] - v[i - 1], 360.0);
    if (d > 180) d -= 360;
    if (d < -180) d += 360;
    v[i] = v[i - 1] + d;
  }
  return v;
}

}  // namespace

CameraPath::CameraPath(const Spec& spec, const Terrain& terrain, const GeoRef* georef)
    : spec_(spec),
      terrain_(terrain),
      georef_(georef),
      info_(terrain.info()),
      exaggeration_(spec.render.vertical_exaggeration) {
  resolve_keyframes();
  compute_times();
  const auto& keys = spec_.keyframes;
  switch (spec_.interpolation) {
    case Interpolation::linear:
      linear_ = std::make_unique<LinearPath>(times_, cells_);
      break;
    case Interpolation::catmull_rom:
      spline_ = std::make_unique<CatmullRomPath>(times_, cells_);
      break;
    case Interpolation::geodesic:
      geodesic_ = std::make_unique<GeodesicPath>(times_, geo_);
      break;
  }
  if (spec_.orbit) build_orbit();
  const bool linear_angles = spec_.interpolation == Interpolation::linear;
  std::vector<double> weight, heading, pitch;
  for (const auto& k : keys) {
    weight.push_back(k.agl ? 1.0 : 0.0);
    heading.push_back(k.heading.value_or(0));
    pitch.push_back(k.pitch.value_or(0));
  }
  agl_weight_ = std::make_unique<ScalarPath>(times_, weight, true);
  heading_ = std::make_unique<ScalarPath>(times_, unwrap_degrees(heading), linear_angles);
  pitch_ = std::make_unique<ScalarPath>(times_, pitch, linear_angles);
  if (spec_.clearance.enabled) build_envelope();
}

void CameraPath::resolve_keyframes() {
  // Cells of a place; checks it lies on a non-periodic map when asked. `base` is its JSON pointer.
  auto to_cells = [&](const Place& p, const std::string& base, bool on_map) -> std::array<double, 2> {
    std::array<double, 2> c{p.x, p.y};
    if (p.geographic) {
      if (!georef_)
        throw Error(pointer(base, "lat"),
                    "geographic coordinates need a georeferenced dataset (manifest with crs and "
                    "geotransform); this terrain has none: give x, y in cells");
      try {
        c = georef_->lonlat_to_cells(p.lon, p.lat);
      } catch (const Error& e) {
        throw Error(pointer(base, "lat"), e.what());
      }
    }
    if (on_map && !info_.periodic) {
      const char* kx = p.geographic ? "lon" : "x";
      const char* ky = p.geographic ? "lat" : "y";
      const std::string where = p.geographic ? " (lat " + number_text(p.lat) + ", lon " + number_text(p.lon) +
                                                   " is cell " + number_text(c[0]) + ", " + number_text(c[1]) + ")"
                                             : "";
      if (!(c[0] >= 0 && c[0] < info_.width))
        throw Error(pointer(base, kx), "x = " + number_text(c[0]) + " is off the map: cells [0, " +
                                           std::to_string(info_.width) + ") (the map is not periodic)" + where);
      if (!(c[1] >= 0 && c[1] < info_.height))
        throw Error(pointer(base, ky), "y = " + number_text(c[1]) + " is off the map: cells [0, " +
                                           std::to_string(info_.height) + ") (the map is not periodic)" + where);
    }
    return c;
  };
  for (std::size_t i = 0; i < spec_.keyframes.size(); ++i) {
    const auto& k = spec_.keyframes[i];
    // A keyframe may lie off the map, as a camera of `voxel render` may (the ground there is the base).
    const auto c = to_cells(k.place, pointer("/keyframes", i), false);
    const double h = metres_to_cells(info_, k.alt_m, exaggeration_);
    cells_.push_back({c[0], c[1], h});
    geo_.push_back({k.place.lat, k.place.lon, h});
  }
  if (spec_.target) {
    const auto& t = *spec_.target;
    // A target may lie beyond the map (a distant peak), unless its altitude is above that ground.
    const auto c = to_cells(t.place, "/target", t.agl);
    double z = metres_to_cells(info_, t.alt_m.value_or(0), exaggeration_);
    if (t.agl) z += terrain_height_cells(terrain_, c[0], c[1], exaggeration_);
    target_ = Vec3{c[0], c[1], z};
  }
}

void CameraPath::compute_times() {
  const auto& keys = spec_.keyframes;
  if (!spec_.speed_mps) {
    for (const auto& k : keys) times_.push_back(*k.t);
    return;
  }
  // Time of each segment = its length / speed: geodesic (or chord in cells) with the altitude change.
  times_.push_back(0);
  for (std::size_t i = 1; i < keys.size(); ++i) {
    const double horizontal =
        spec_.geographic && spec_.interpolation == Interpolation::geodesic
            ? geodesic_distance_m(keys[i - 1].place.lat, keys[i - 1].place.lon, keys[i].place.lat, keys[i].place.lon)
            : std::hypot(cells_[i][0] - cells_[i - 1][0], cells_[i][1] - cells_[i - 1][1]) * info_.cell_size_m;
    const double length = std::hypot(horizontal, keys[i].alt_m - keys[i - 1].alt_m);
    if (!(length > 0))
      throw Error(pointer("/keyframes", i),
                  "is at the same place as keyframe " + std::to_string(i - 1) +
                      ": with a speed, consecutive keyframes must differ (times must increase)");
    times_.push_back(times_.back() + length / *spec_.speed_mps);
  }
}

void CameraPath::build_orbit() {
  const OrbitSpec& o = *spec_.orbit;
  const double radius = o.radius_m / info_.cell_size_m;
  orbit_ = std::make_unique<OrbitPath>(cells_[0], radius, o.start_deg, o.turns, o.duration);
  if (info_.periodic) return;
  // On a bounded map the whole circle must be on it (its extreme points in x and y suffice).
  const double x = cells_[0][0], y = cells_[0][1];
  if (x - radius < 0 || x + radius >= info_.width || y - radius < 0 || y + radius >= info_.height)
    throw Error("/path/radius_m", number_text(o.radius_m) + " m (" + number_text(radius) + " cells) around cell " +
                                      number_text(x) + ", " + number_text(y) + " leaves the map: cells [0, " +
                                      std::to_string(info_.width) + ") x [0, " + std::to_string(info_.height) +
                                      ") (the map is not periodic)");
}

CameraPath::Base CameraPath::base_at(double t) const {
  Base b{};
  if (orbit_) {
    const Vec3 p = orbit_->at(t);
    return {p[0], p[1], p[2], std::nullopt, std::nullopt};
  }
  if (geodesic_) {
    const Vec3 g = geodesic_->at(t);
    const auto c = georef_->lonlat_to_cells(g[1], g[0]);
    return {c[0], c[1], g[2], g[0], g[1]};
  }
  const Vec3 p = spline_ ? spline_->at(t) : linear_->at(t);
  b.x = p[0];
  b.y = p[1];
  b.h = p[2];
  return b;
}

void CameraPath::build_envelope() {
  const double T = duration();
  // Sample spacing of about half a cell keeps the bound tight; the count is capped for very long
  // paths (the bound stays safe, only more conservative). Cost: at most kMaxEnvelopeSamples
  // samples, each a bilinear height and a box of at most GroundBound::kMaxBoxSamples reads, so
  // planning is bounded whatever the path's length (a path 1e8 cells long costs what 131 072 do).
  double length = 0;
  const std::size_t probe = std::clamp<std::size_t>(64 * spec_.keyframes.size(), 256, 1 << 16);
  Base prev = base_at(0);
  for (std::size_t j = 1; j < probe; ++j) {
    const Base b = base_at(T * double(j) / double(probe - 1));
    length += std::hypot(b.x - prev.x, b.y - prev.y);
    prev = b;
  }
  constexpr double kMaxEnvelopeSamples = 1 << 18;
  const double wanted = std::isfinite(length) ? std::ceil(length / 0.5) + 1 : kMaxEnvelopeSamples;
  const std::size_t n = std::size_t(std::clamp(wanted, 257.0, kMaxEnvelopeSamples));
  std::vector<std::array<double, 2>> xy(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Base b = base_at(T * double(j) / double(n - 1));
    xy[j] = {b.x, b.y};
  }
  GroundBound bound(terrain_, exaggeration_);
  const double window = spec_.clearance.smoothing_m / info_.cell_size_m;
  envelope_ = ground_envelope(xy, 0, T, window, bound);
  clearance_cells_ = metres_to_cells(info_, spec_.clearance.min_m, exaggeration_);
}

Vec3 CameraPath::position_at(double t) const {
  const Base b = base_at(t);
  double z = b.h;
  if (envelope_) {
    // agl keyframes ride on the smoothed ground; nothing goes below the upper envelope + clearance.
    z = std::max(b.h + agl_weight_->at(t) * envelope_->mean_at(t), envelope_->at(t) + clearance_cells_);
  }
  return {b.x, b.y, z};
}

// Direction of travel by a central difference, widened until the camera has moved (it may rest
// at a keyframe); zero when it never moves.
Vec3 CameraPath::direction_of_travel(double t) const {
  const double T = duration();
  for (double dt = std::max(1e-6, T * 1e-7); dt < 4 * T; dt *= 4) {
    const double a = std::max(0.0, t - dt), b = std::min(T, t + dt);
    const Vec3 p = position_at(a), q = position_at(b);
    const Vec3 d{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double scale = 1 + std::abs(p[0]) + std::abs(p[1]);
    if (std::hypot(d[0], d[1]) > 1e-9 * scale) return d;
  }
  return {0, 0, 0};
}

double CameraPath::heading_at(double t, const Base& b, const Vec3& p) const {
  // Geographic specs give true headings; the camera needs grid headings (h - convergence).
  auto to_grid = [&](double true_heading) {
    if (!spec_.geographic) return true_heading;
    double lat = b.lat.value_or(0), lon = b.lon.value_or(0);
    if (!b.lat) {
      const auto ll = georef_->cells_to_lonlat(b.x, b.y);
      lon = ll[0];
      lat = ll[1];
    }
    return true_heading - georef_->convergence_deg(lon, lat);
  };
  switch (spec_.heading.mode) {
    case AngleMode::keyframes:
      return wrap360(to_grid(heading_->at(t)));
    case AngleMode::fixed:
      return wrap360(to_grid(spec_.heading.value));
    case AngleMode::path: {
      const Vec3 d = direction_of_travel(t);
      if (d[0] == 0 && d[1] == 0) return wrap360(spec_.heading.value);
      return wrap360(degrees(std::atan2(d[0], -d[1])) + spec_.heading.value);
    }
    case AngleMode::target: {
      const double dx = (*target_)[0] - p[0], dy = (*target_)[1] - p[1];
      if (dx == 0 && dy == 0) return wrap360(spec_.heading.value);
      return wrap360(degrees(std::atan2(dx, -dy)) + spec_.heading.value);
    }
  }
  return 0;
}

double CameraPath::pitch_at(double t, const Vec3& p) const {
  double pitch = 0;
  switch (spec_.pitch.mode) {
    case AngleMode::keyframes:
      pitch = pitch_->at(t);
      break;
    case AngleMode::fixed:
      pitch = spec_.pitch.value;
      break;
    case AngleMode::path: {
      const Vec3 d = direction_of_travel(t);
      pitch = degrees(std::atan2(d[2], std::hypot(d[0], d[1]))) + spec_.pitch.value;
      break;
    }
    case AngleMode::target: {
      const double dist = std::hypot((*target_)[0] - p[0], (*target_)[1] - p[1]);
      pitch = degrees(std::atan2((*target_)[2] - p[2], dist)) + spec_.pitch.value;
      break;
    }
  }
  return std::clamp(pitch, -89.0, 89.0);  // the camera contract's domain is (-90, 90)
}

FlyoverFrame CameraPath::camera_at(double t) const {
  t = std::clamp(t, 0.0, duration());
  Base b = base_at(t);
  if (spec_.geographic && !b.lat) {
    const auto ll = georef_->cells_to_lonlat(b.x, b.y);
    b.lon = ll[0];
    b.lat = ll[1];
  }
  const Vec3 p = position_at(t);
  FlyoverFrame f;
  f.t = t;
  Camera& c = f.camera;
  c.x = p[0];
  c.y = p[1];
  c.z = p[2];
  c.heading_deg = heading_at(t, b, p);
  c.pitch_deg = pitch_at(t, p);
  c.fov_deg = spec_.render.fov;
  c.width = spec_.render.width;
  c.height = spec_.render.height;
  c.distance = spec_.render.distance;
  const double cells_per_metre = metres_to_cells(info_, 1.0, exaggeration_);
  f.alt_m = p[2] / cells_per_metre;
  f.ground_m = terrain_height_cells(terrain_, p[0], p[1], exaggeration_) / cells_per_metre;
  f.lat = b.lat;
  f.lon = b.lon;
  return f;
}

}  // namespace voxel::flyover
