// Interpolation primitives: Catmull-Rom passes its keyframes with continuous velocity, the
// monotone cubic never overshoots, geodesic segments follow GeographicLib's direct solution.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <GeographicLib/Geodesic.hpp>

#include "voxel/flyover/flyover_path.hpp"

using voxel::Vec3;

namespace {

// Irregular keyframes: uneven times, sharp turns, a climb, one near-duplicate pair.
struct Keys {
  std::vector<double> t{0, 0.7, 2.9, 3.0, 6.5, 7.0, 11.2};
  std::vector<Vec3> p{{0, 0, 100},    {40, -5, 120},  {45, 80, 300}, {46, 81, 301},
                      {-60, 30, 150}, {-65, 20, 140}, {200, 200, 90}};
};

double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

}  // namespace

TEST(CatmullRom, PassesThroughEveryKeyframeAtItsTime) {
  Keys k;
  voxel::CatmullRomPath path(k.t, k.p);
  for (std::size_t i = 0; i < k.t.size(); ++i) {
    const Vec3 q = path.at(k.t[i]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(q[c], k.p[i][c], 1e-9) << "keyframe " << i << " axis " << c;
  }
}

TEST(CatmullRom, VelocityIsContinuousAtKeyframes) {
  Keys k;
  voxel::CatmullRomPath path(k.t, k.p);
  for (std::size_t i = 1; i + 1 < k.t.size(); ++i) {
    const double eps = 1e-7;
    const Vec3 left = path.velocity(k.t[i] - eps), right = path.velocity(k.t[i] + eps);
    const double scale = 1 + norm(left);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(left[c], right[c], 1e-4 * scale) << "keyframe " << i << " axis " << c;
  }
}

TEST(CatmullRom, AnalyticVelocityMatchesFiniteDifferences) {
  Keys k;
  voxel::CatmullRomPath path(k.t, k.p);
  for (double t = 0.013; t < 11.2; t += 0.173) {
    const double h = 1e-6;
    const Vec3 a = path.at(t - h), b = path.at(t + h), v = path.velocity(t);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR((b[c] - a[c]) / (2 * h), v[c], 1e-3 * (1 + std::abs(v[c]))) << t;
  }
}

TEST(CatmullRom, VelocityHasNoJumpAnywhereOnADenseGrid) {
  // A jump would show as a large change of velocity between neighbouring samples.
  Keys k;
  voxel::CatmullRomPath path(k.t, k.p);
  const double dt = 1e-4;
  Vec3 prev = path.velocity(0);
  double worst = 0;
  for (double t = dt; t <= 11.2; t += dt) {
    const Vec3 v = path.velocity(t);
    worst = std::max(worst, norm({v[0] - prev[0], v[1] - prev[1], v[2] - prev[2]}));
    prev = v;
  }
  EXPECT_LT(worst, 1.0);  // cells/s per 0.1 ms; a discontinuity at a keyframe would be tens
}

TEST(CatmullRom, EqualConsecutiveKeyframesHoverWithoutNaN) {
  voxel::CatmullRomPath path({0, 1, 2, 3}, {{0, 0, 0}, {10, 0, 0}, {10, 0, 0}, {20, 5, 0}});
  for (double t = 0; t <= 3; t += 0.01) {
    const Vec3 q = path.at(t), v = path.velocity(t);
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(q[c]) && std::isfinite(v[c])) << t;
  }
  const Vec3 mid = path.at(1.5);
  EXPECT_NEAR(mid[0], 10, 1e-6);
  EXPECT_NEAR(mid[1], 0, 1e-6);
}

TEST(CatmullRom, TwoKeyframesAreAStraightLine) {
  voxel::CatmullRomPath path({0, 2}, {{100, 100, 200}, {100, -100, 200}});
  for (double t = 0; t <= 2; t += 0.1) {
    const Vec3 q = path.at(t);
    EXPECT_NEAR(q[0], 100, 1e-9);
    EXPECT_NEAR(q[2], 200, 1e-9);
  }
  EXPECT_NEAR(path.at(1)[1], 0, 1e-9);  // symmetric ends: half way at half time
}

TEST(LinearPath, InterpolatesAndClampsOutside) {
  voxel::LinearPath path({0, 1, 3}, {{0, 0, 0}, {10, 0, 0}, {10, 20, 4}});
  EXPECT_NEAR(path.at(0.5)[0], 5, 1e-12);
  EXPECT_NEAR(path.at(2)[1], 10, 1e-12);
  EXPECT_NEAR(path.at(2)[2], 2, 1e-12);
  EXPECT_NEAR(path.at(-5)[0], 0, 1e-12);
  EXPECT_NEAR(path.at(99)[1], 20, 1e-12);
  EXPECT_NEAR(path.velocity(2)[1], 10, 1e-12);
}

TEST(ScalarPath, MonotoneCubicNeverOvershootsItsKeyframes) {
  voxel::ScalarPath s({0, 1, 2, 3, 4}, {0, 0, 90, 90, 80}, false);
  for (double t = 0; t <= 4; t += 0.001) {
    const double v = s.at(t);
    EXPECT_GE(v, -1e-9);
    EXPECT_LE(v, 90 + 1e-9);
    if (t >= 2 && t <= 3) {
      EXPECT_NEAR(v, 90, 1e-9);  // flat between equal keyframes
    }
  }
  EXPECT_NEAR(s.at(2), 90, 1e-12);
}

TEST(Geodesic, LongPathFollowsGeographicLibDirect) {
  // Keyframes placed along one geodesic from Longyearbyen heading 137 degrees, 0 to 15000 km,
  // with times proportional to distance: every point of the path must be Direct(start, azi, s).
  const auto& g = GeographicLib::Geodesic::WGS84();
  const double lat0 = 78.22, lon0 = 15.65, azi0 = 137.0, speed = 250.0;  // m/s
  std::vector<double> dist{0, 1.2e6, 4.0e6, 9.5e6, 15.0e6};
  std::vector<double> times;
  std::vector<Vec3> keys;
  for (double s : dist) {
    double lat, lon;
    g.Direct(lat0, lon0, azi0, s, lat, lon);
    times.push_back(s / speed);
    keys.push_back({lat, lon, 1000 + s * 1e-4});
  }
  voxel::GeodesicPath path(times, keys);
  double worst = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = times.back() * k / 1000.0;
    double lat, lon;
    g.Direct(lat0, lon0, azi0, t * speed, lat, lon);
    const Vec3 q = path.at(t);
    double miss;
    g.Inverse(lat, lon, q[0], q[1], miss);
    worst = std::max(worst, miss);
    EXPECT_NEAR(q[2], 1000 + t * speed * 1e-4, 1e-6);
  }
  EXPECT_LT(worst, 1e-3) << "metres off the direct solution";
  EXPECT_NEAR(path.segment_length_m(3), 5.5e6, 1e-3);
}
