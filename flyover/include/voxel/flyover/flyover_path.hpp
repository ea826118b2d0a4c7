#pragma once
// Interpolation of keyframes over time: the pieces plan_flyover builds a camera path from.
//
// Times are seconds and strictly increasing (callers check); evaluation outside [t_0, t_n-1] is
// clamped to the end keyframes. Points are plain triples; what they mean (cells, or lat/lon/alt)
// is the caller's business, except for GeodesicPath.
#include <array>
#include <vector>

namespace voxel {

using Vec3 = std::array<double, 3>;

// Piecewise linear in time: C0, constant velocity on each segment.
class LinearPath {
 public:
  LinearPath(std::vector<double> times, std::vector<Vec3> points);
  Vec3 at(double t) const;
  Vec3 velocity(double t) const;  // per second; the right-hand derivative at keyframes

 private:
  std::vector<double> t_;
  std::vector<Vec3> p_;
};

// Centripetal Catmull-Rom (alpha = 1/2: knots spaced by sqrt of the chord, so no cusps or
// self-intersections within a segment) through every keyframe. The curve is C1 in its knot
// parameter tau; time maps to tau by a monotone C1 cubic (Fritsch-Carlson) through
// (t_i, tau_i), so the point passes keyframe i exactly at t_i and the velocity in time is
// continuous everywhere, keyframes included. The ends use reflected phantom points.
// Consecutive equal keyframes make the camera hover (zero velocity on that segment and at its ends).
class CatmullRomPath {
 public:
  CatmullRomPath(std::vector<double> times, std::vector<Vec3> points);
  Vec3 at(double t) const;
  Vec3 velocity(double t) const;  // per second, analytic

 private:
  std::size_t segment(double t) const;
  std::vector<double> t_, tau_, tau_slope_;  // time knots, curve knots, dtau/dt at the knots
  std::vector<Vec3> p_, m_;                  // points, tangents dP/dtau
};

// Monotone cubic (Fritsch-Carlson / PCHIP) in time for scalars such as heading and pitch:
// C1, passes every keyframe, never overshoots between two keyframes.
class ScalarPath {
 public:
  ScalarPath(std::vector<double> times, std::vector<double> values, bool linear);
  double at(double t) const;

 private:
  std::vector<double> t_, v_, m_;
  bool linear_;
};

// Slopes of the monotone cubic through (x_i, y_i), x strictly increasing (shared with the paths).
std::vector<double> monotone_slopes(const std::vector<double>& x, const std::vector<double>& y);

// Geodesics on the WGS 84 ellipsoid between consecutive keyframes (lat, lon in degrees, alt in
// any unit): on segment i the point moves along the geodesic from keyframe i to i+1 at constant
// speed (distance fraction = time fraction); alt is linear in time. lat in [-90, 90].
// at() returns (lat, lon, alt) with lon in [-180, 180].
class GeodesicPath {
 public:
  GeodesicPath(std::vector<double> times, std::vector<Vec3> lat_lon_alt);
  Vec3 at(double t) const;
  double segment_length_m(std::size_t i) const { return s12_[i]; }

 private:
  std::vector<double> t_, s12_, azi1_;
  std::vector<Vec3> p_;
};

// A circle at constant angular speed: the point is at bearing start_deg + 360 * turns * t / duration
// (clockwise from north, north = -y as in the camera contract) from the centre, `radius` away, at the
// centre's third coordinate. t is clamped to [0, duration]. Units are the caller's (cells here).
class OrbitPath {
 public:
  OrbitPath(Vec3 centre, double radius, double start_deg, double turns, double duration);
  Vec3 at(double t) const;
  double bearing_deg(double t) const;  // of the point from the centre, unwrapped

 private:
  Vec3 c_;
  double r_, start_, turns_, duration_;
};

// Geodesic distance in metres between two (lat, lon) points on WGS 84.
double geodesic_distance_m(double lat1, double lon1, double lat2, double lon2);

}  // namespace voxel
