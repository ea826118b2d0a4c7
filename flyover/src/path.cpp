// Keyframe interpolation: linear, centripetal Catmull-Rom (retimed by a monotone cubic), monotone
// scalars, and WGS 84 geodesics. See flyover_path.hpp for the contracts.
#include "voxel/flyover/flyover_path.hpp"

#include <algorithm>
#include <cmath>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>

#include "voxel/core/angles.hpp"

namespace voxel {

namespace {

// Index i of the segment [t_i, t_i+1] holding t (clamped to the first and last segment).
std::size_t find_segment(const std::vector<double>& t, double time) {
  auto it = std::upper_bound(t.begin(), t.end(), time);
  std::size_t i = it == t.begin() ? 0 : std::size_t(it - t.begin()) - 1;
  return std::min(i, t.size() - 2);
}

double clamp01(double u) { return std::clamp(u, 0.0, 1.0); }

// Cubic Hermite basis on s in [0, 1] and its derivative.
struct Hermite {
  double h00, h10, h01, h11;
};
Hermite basis(double s) {
  const double s2 = s * s, s3 = s2 * s;
  return {2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2};
}
Hermite basis_derivative(double s) {
  const double s2 = s * s;
  return {6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s};
}

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

std::vector<double> monotone_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> m(n, 0.0);
  if (n < 2) return m;
  std::vector<double> h(n - 1), d(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x[k + 1] - x[k];
    d[k] = (y[k + 1] - y[k]) / h[k];
  }
  if (n == 2) return {d[0], d[0]};
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (d[k - 1] * d[k] <= 0) continue;  // local extremum of the data: flat, no overshoot
    const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
    m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k]);
  }
  // Ends: the three-point estimate, limited as in Fritsch-Carlson so the end segment stays monotone.
  auto end_slope = [](double h0, double h1, double d0, double d1) {
    double s = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (s * d0 <= 0) return 0.0;
    if (d0 * d1 <= 0 && std::abs(s) > 3 * std::abs(d0)) return 3 * d0;
    return s;
  };
  m[0] = end_slope(h[0], h[1], d[0], d[1]);
  m[n - 1] = end_slope(h[n - 2], h[n - 3], d[n - 2], d[n - 3]);
  return m;
}

// ---- LinearPath ----

LinearPath::LinearPath(std::vector<double> times, std::vector<Vec3> points)
    : t_(std::move(times)), p_(std::move(points)) {}

Vec3 LinearPath::at(double t) const {
  const std::size_t i = find_segment(t_, t);
  const double u = clamp01((t - t_[i]) / (t_[i + 1] - t_[i]));
  Vec3 r;
  for (int c = 0; c < 3; ++c) r[c] = p_[i][c] + u * (p_[i + 1][c] - p_[i][c]);
  return r;
}

Vec3 LinearPath::velocity(double t) const {
  const std::size_t i = find_segment(t_, t);
  Vec3 v;
  for (int c = 0; c < 3; ++c) v[c] = (p_[i + 1][c] - p_[i][c]) / (t_[i + 1] - t_[i]);
  return v;
}

// ---- CatmullRomPath ----

CatmullRomPath::CatmullRomPath(std::vector<double> times, std::vector<Vec3> points)
    : t_(std::move(times)), p_(std::move(points)) {
  const std::size_t n = p_.size();
  // Centripetal knot spacing sqrt(|P_i+1 - P_i|). Equal neighbours get a tiny spacing, which makes
  // their tangents vanish (hover) instead of dividing by zero.
  std::vector<double> d(n - 1);
  double largest = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    d[i] = std::sqrt(distance(p_[i], p_[i + 1]));
    largest = std::max(largest, d[i]);
  }
  const double tiny = 1e-9 * (largest > 0 ? largest : 1.0);
  for (auto& di : d) di = std::max(di, tiny);
  tau_.assign(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) tau_[i + 1] = tau_[i] + d[i];

  // Tangent dP/dtau at P_i of the non-uniform Catmull-Rom (Barry-Goldman) spline:
  // (P_i - P_i-1)/d0 - (P_i+1 - P_i-1)/(d0 + d1) + (P_i+1 - P_i)/d1. At the ends a phantom point
  // reflected through the end keyframe reduces it to the chord slope.
  m_.assign(n, Vec3{0, 0, 0});
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      if (i == 0) {
        m_[i][c] = (p_[1][c] - p_[0][c]) / d[0];
      } else if (i + 1 == n) {
        m_[i][c] = (p_[i][c] - p_[i - 1][c]) / d[i - 1];
      } else {
        const double d0 = d[i - 1], d1 = d[i];
        m_[i][c] =
            (p_[i][c] - p_[i - 1][c]) / d0 - (p_[i + 1][c] - p_[i - 1][c]) / (d0 + d1) + (p_[i + 1][c] - p_[i][c]) / d1;
      }
    }
  }
  tau_slope_ = monotone_slopes(t_, tau_);
}

std::size_t CatmullRomPath::segment(double t) const { return find_segment(t_, t); }

Vec3 CatmullRomPath::at(double t) const {
  const std::size_t i = segment(t);
  const double h = t_[i + 1] - t_[i];
  const double u = clamp01((t - t_[i]) / h);
  const Hermite bt = basis(u);
  const double tau =
      bt.h00 * tau_[i] + bt.h10 * h * tau_slope_[i] + bt.h01 * tau_[i + 1] + bt.h11 * h * tau_slope_[i + 1];
  const double dt = tau_[i + 1] - tau_[i];
  const double s = clamp01((tau - tau_[i]) / dt);
  const Hermite b = basis(s);
  Vec3 r;
  for (int c = 0; c < 3; ++c)
    r[c] = b.h00 * p_[i][c] + b.h10 * dt * m_[i][c] + b.h01 * p_[i + 1][c] + b.h11 * dt * m_[i + 1][c];
  return r;
}

Vec3 CatmullRomPath::velocity(double t) const {
  const std::size_t i = segment(t);
  const double h = t_[i + 1] - t_[i];
  const double u = clamp01((t - t_[i]) / h);
  const Hermite bt = basis(u), btd = basis_derivative(u);
  const double tau =
      bt.h00 * tau_[i] + bt.h10 * h * tau_slope_[i] + bt.h01 * tau_[i + 1] + bt.h11 * h * tau_slope_[i + 1];
  const double dtau_dt =
      (btd.h00 * tau_[i] + btd.h10 * h * tau_slope_[i] + btd.h01 * tau_[i + 1] + btd.h11 * h * tau_slope_[i + 1]) / h;
  const double dt = tau_[i + 1] - tau_[i];
  const double s = clamp01((tau - tau_[i]) / dt);
  const Hermite bd = basis_derivative(s);
  Vec3 v;
  for (int c = 0; c < 3; ++c) {
    const double dp_dtau =
        (bd.h00 * p_[i][c] + bd.h10 * dt * m_[i][c] + bd.h01 * p_[i + 1][c] + bd.h11 * dt * m_[i + 1][c]) / dt;
    v[c] = dp_dtau * dtau_dt;
  }
  return v;
}

// ---- ScalarPath ----

ScalarPath::ScalarPath(std::vector<double> times, std::vector<double> values, bool linear)
    : t_(std::move(times)), v_(std::move(values)), linear_(linear) {
  if (!linear_) m_ = monotone_slopes(t_, v_);
}

double ScalarPath::at(double t) const {
  const std::size_t i = find_segment(t_, t);
  const double h = t_[i + 1] - t_[i];
  const double u = clamp01((t - t_[i]) / h);
  if (linear_) return v_[i] + u * (v_[i + 1] - v_[i]);
  const Hermite b = basis(u);
  return b.h00 * v_[i] + b.h10 * h * m_[i] + b.h01 * v_[i + 1] + b.h11 * h * m_[i + 1];
}

// ---- GeodesicPath ----

GeodesicPath::GeodesicPath(std::vector<double> times, std::vector<Vec3> lat_lon_alt)
    : t_(std::move(times)), p_(std::move(lat_lon_alt)) {
  const auto& g = GeographicLib::Geodesic::WGS84();
  for (std::size_t i = 0; i + 1 < p_.size(); ++i) {
    double s12 = 0, azi1 = 0, azi2 = 0;
    g.Inverse(p_[i][0], p_[i][1], p_[i + 1][0], p_[i + 1][1], s12, azi1, azi2);
    s12_.push_back(s12);
    azi1_.push_back(azi1);
  }
}

Vec3 GeodesicPath::at(double t) const {
  const std::size_t i = find_segment(t_, t);
  const double u = clamp01((t - t_[i]) / (t_[i + 1] - t_[i]));
  // One GeodesicLine per evaluation from the segment's start and azimuth: Position(u * s12).
  const GeographicLib::GeodesicLine line(GeographicLib::Geodesic::WGS84(), p_[i][0], p_[i][1], azi1_[i]);
  double lat = 0, lon = 0;
  line.Position(u * s12_[i], lat, lon);
  return {lat, lon, p_[i][2] + u * (p_[i + 1][2] - p_[i][2])};
}

OrbitPath::OrbitPath(Vec3 centre, double radius, double start_deg, double turns, double duration)
    : c_(centre), r_(radius), start_(start_deg), turns_(turns), duration_(duration) {}

double OrbitPath::bearing_deg(double t) const { return start_ + 360.0 * turns_ * clamp01(t / duration_); }

Vec3 OrbitPath::at(double t) const {
  const double b = radians(bearing_deg(t));
  // Bearing clockwise from north (-y): east (+x) is sin, north is -cos along y.
  return {c_[0] + r_ * std::sin(b), c_[1] - r_ * std::cos(b), c_[2]};
}

double geodesic_distance_m(double lat1, double lon1, double lat2, double lon2) {
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(lat1, lon1, lat2, lon2, s12);
  return s12;
}

}  // namespace voxel
