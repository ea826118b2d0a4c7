// Vincenty's inverse geodesic (Survey Review 23(176), 1975): distance and forward azimuths
// between two points on an ellipsoid, an algorithm independent of GeographicLib's (Karney's
// series), so that tests can check the product's GeographicLib-built paths without repeating its
// steps. Accurate to about 0.5 mm on the ellipsoid; it may fail to converge only for nearly
// antipodal points, which it reports by throwing.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace voxel::test {

struct VincentyInverse {
  double s12_m;     // geodesic distance, metres
  double azi1_deg;  // forward azimuth at point 1, degrees clockwise from north, (-180, 180]
  double azi2_deg;  // forward azimuth at point 2 (the direction of travel on arrival)
};

// Latitudes and longitudes in degrees; a the semi-major axis in metres, f the flattening.
inline VincentyInverse vincenty_inverse(double lat1, double lon1, double lat2, double lon2, double a = 6378137.0,
                                        double f = 1 / 298.257223563) {
  const double rad = std::numbers::pi / 180, b = a * (1 - f);
  const double L = (lon2 - lon1) * rad;
  const double U1 = std::atan((1 - f) * std::tan(lat1 * rad)), U2 = std::atan((1 - f) * std::tan(lat2 * rad));
  const double sinU1 = std::sin(U1), cosU1 = std::cos(U1), sinU2 = std::sin(U2), cosU2 = std::cos(U2);
  double lambda = L, sin_sigma = 0, cos_sigma = 1, sigma = 0, cos2_alpha = 1, cos_2sm = 0;
  for (int i = 0;; ++i) {
    if (i == 200) throw std::runtime_error("vincenty_inverse: no convergence (nearly antipodal points)");
    const double sin_l = std::sin(lambda), cos_l = std::cos(lambda);
    sin_sigma = std::hypot(cosU2 * sin_l, cosU1 * sinU2 - sinU1 * cosU2 * cos_l);
    if (sin_sigma == 0) return {0, 0, 0};  // the same point
    cos_sigma = sinU1 * sinU2 + cosU1 * cosU2 * cos_l;
    sigma = std::atan2(sin_sigma, cos_sigma);
    const double sin_alpha = cosU1 * cosU2 * sin_l / sin_sigma;
    cos2_alpha = 1 - sin_alpha * sin_alpha;
    cos_2sm = cos2_alpha != 0 ? cos_sigma - 2 * sinU1 * sinU2 / cos2_alpha : 0;  // 0 on the equator
    const double C = f / 16 * cos2_alpha * (4 + f * (4 - 3 * cos2_alpha));
    const double next = L + (1 - C) * f * sin_alpha *
                                (sigma + C * sin_sigma * (cos_2sm + C * cos_sigma * (-1 + 2 * cos_2sm * cos_2sm)));
    const bool done = std::abs(next - lambda) < 1e-13;
    lambda = next;
    if (done) break;
  }
  const double u2 = cos2_alpha * (a * a - b * b) / (b * b);
  const double A = 1 + u2 / 16384 * (4096 + u2 * (-768 + u2 * (320 - 175 * u2)));
  const double B = u2 / 1024 * (256 + u2 * (-128 + u2 * (74 - 47 * u2)));
  const double d_sigma =
      B * sin_sigma *
      (cos_2sm + B / 4 *
                     (cos_sigma * (-1 + 2 * cos_2sm * cos_2sm) -
                      B / 6 * cos_2sm * (-3 + 4 * sin_sigma * sin_sigma) * (-3 + 4 * cos_2sm * cos_2sm)));
  const double sin_l = std::sin(lambda), cos_l = std::cos(lambda);
  const double azi1 = std::atan2(cosU2 * sin_l, cosU1 * sinU2 - sinU1 * cosU2 * cos_l);
  const double azi2 = std::atan2(cosU1 * sin_l, -sinU1 * cosU2 + cosU1 * sinU2 * cos_l);
  return {b * A * (sigma - d_sigma), azi1 / rad, azi2 / rad};
}

}  // namespace voxel::test
