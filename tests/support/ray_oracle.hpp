#pragma once
// An image oracle outside the renderer: brute-force rays against a bilinear height field, written
// from the contract (docs/design.md "The camera model", docs/camera.md) and sharing no code with
// renderer/. Double precision throughout; each column is marched in fine fixed steps of ground
// (kGroundStep cells, whatever the slope), each row's first crossing is refined by bisection, and
// where the march steps from no surface onto it (out of a nodata hole, onto a bounded map) it
// bisects back to the edge, whose face every ray below it meets there. Its one approximation: a
// crossing shorter than a step along the ray (a peak that the ray enters and leaves within
// kGroundStep cells of ground) can be missed.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace voxel::test::oracle {

// A height field of W x H samples: sample (i, j) sits at the cell centre (i + 0.5, j + 0.5);
// heights in cells (z up), colours 0..255 per channel; `valid` false marks nodata (no surface).
struct Field {
  int width = 0, height = 0;
  bool periodic = true;
  std::vector<double> z;                   // row-major, cells
  std::vector<std::array<double, 3>> rgb;  // row-major
  std::vector<bool> valid;                 // empty: every sample valid
  std::optional<double> sea;               // cells: the surface is max(terrain, sea), water-coloured
  std::array<double, 3> water{30, 80, 130};
  double metres_per_cell_z = 1;  // for the water's depth shading (metres = cells x this)
  double curvature_kappa = 0;    // ground drops by kappa s^2 cells at horizontal distance s cells
};

struct Cam {
  double x, y, z;  // cells
  double heading_deg, pitch_deg, fov_deg;
  int width, height;
  double near = 0.05, distance;
};

struct Hit {
  double d = std::numeric_limits<double>::infinity();  // depth along f; infinity: sky
  std::array<double, 3> rgb{};
};

inline constexpr double kGroundStep = 1.0 / 64;  // cells of ground per march step

// The bilinear surface at (x, y) with its colour; nullopt where there is none (off a bounded map,
// or a cell with a nodata corner).
struct Point {
  double z;
  std::array<double, 3> rgb;
};
inline std::optional<Point> surface(const Field& f, double x, double y) {
  if (!f.periodic && (x < 0 || y < 0 || x >= f.width || y >= f.height)) return std::nullopt;
  const double gx = x - 0.5, gy = y - 0.5;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const double tx = gx - fx, ty = gy - fy;
  auto wrap = [](long long v, int n) { return int(((v % n) + n) % n); };
  auto clampi = [](long long v, int n) { return int(std::min<long long>(std::max<long long>(v, 0), n - 1)); };
  auto index = [&](long long i, long long j) {
    const int ii = f.periodic ? wrap(i, f.width) : clampi(i, f.width);
    const int jj = f.periodic ? wrap(j, f.height) : clampi(j, f.height);
    return std::size_t(jj) * f.width + ii;
  };
  const long long i0 = (long long)fx, j0 = (long long)fy;
  const std::size_t k[4] = {index(i0, j0), index(i0 + 1, j0), index(i0, j0 + 1), index(i0 + 1, j0 + 1)};
  const double w[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
  Point p{0, {0, 0, 0}};
  for (int m = 0; m < 4; ++m) {
    if (!f.valid.empty() && !f.valid[k[m]]) return std::nullopt;
    p.z += w[m] * f.z[k[m]];
    for (int ch = 0; ch < 3; ++ch) p.rgb[ch] += w[m] * f.rgb[k[m]][ch];
  }
  if (f.sea && *f.sea > p.z) {
    const double depth_m = (*f.sea - p.z) * f.metres_per_cell_z;
    const double shade = 0.4 + 0.6 * std::exp(-depth_m / 30);
    for (int ch = 0; ch < 3; ++ch) p.rgb[ch] = f.water[ch] * shade;
    p.z = *f.sea;
  }
  return p;
}

// The base of a bounded map: the sea level when there is one, else its lowest valid height.
inline double base_of(const Field& f) {
  if (f.sea) return *f.sea;
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < f.z.size(); ++k)
    if (f.valid.empty() || f.valid[k]) m = std::min(m, f.z[k]);
  return m;
}

// The first depth >= 0 at which (x, y) + d (vx, vy) is inside [0, W) x [0, H) (0 when it starts
// there, infinity when it never gets there).
inline double entry_depth(const Field& f, double x, double y, double vx, double vy) {
  double in = 0, out = std::numeric_limits<double>::infinity();
  auto axis = [&](double p, double v, double size) {
    if (v == 0) {
      if (p < 0 || p >= size) in = std::numeric_limits<double>::infinity();
      return;
    }
    const double a = -p / v, b = (size - p) / v;
    in = std::max(in, std::min(a, b));
    out = std::min(out, std::max(a, b));
  };
  axis(x, vx, f.width);
  axis(y, vy, f.height);
  return in < out ? in : std::numeric_limits<double>::infinity();
}

// Every pixel's first hit (one ray through each pixel centre), row-major.
inline std::vector<Hit> trace(const Field& field, const Cam& cam) {
  const double deg = std::numbers::pi / 180;
  const double fxv = std::sin(cam.heading_deg * deg), fyv = -std::cos(cam.heading_deg * deg);
  const double rxv = std::cos(cam.heading_deg * deg), ryv = std::sin(cam.heading_deg * deg);
  const double F = (cam.width / 2.0) / std::tan(cam.fov_deg * deg / 2);
  const double yh = cam.height / 2.0 + F * std::tan(cam.pitch_deg * deg);
  std::vector<Hit> hits(std::size_t(cam.width) * cam.height);
  for (int c = 0; c < cam.width; ++c) {
    const double u = (c + 0.5 - cam.width / 2.0) / F;
    const double vx = fxv + u * rxv, vy = fyv + u * ryv, speed = std::hypot(vx, vy);
    // The ground under depth d, lowered by the curvature drop, and the gap of row r's ray above it.
    auto ground = [&](double d) {
      auto p = surface(field, cam.x + d * vx, cam.y + d * vy);
      if (p) p->z -= field.curvature_kappa * (d * speed) * (d * speed);
      return p;
    };
    auto below_surface = [&](int r, double d, const std::optional<Point>& p) {
      return p && p->z >= cam.z + (yh - (r + 0.5)) * d / F;
    };
    const double lo = std::min(cam.near, cam.distance), step = kGroundStep / speed;
    int next_row = cam.height - 1;  // rows below it are hit; it and above are not yet
    // Seen from outside, a bounded map is a block standing on its base: a ray below the base where
    // it first crosses the map's outline sees nothing (docs/camera.md, "The map's own edge").
    if (const double in = entry_depth(field, cam.x, cam.y, vx, vy); !field.periodic && in > lo) {
      const double base = base_of(field), drop = field.curvature_kappa * (in * speed) * (in * speed);
      while (next_row >= 0 && cam.z + (yh - (next_row + 0.5)) * in / F < base - drop) --next_row;
    }
    double prev = lo;
    bool prev_on_surface = false;
    for (long k = 0; next_row >= 0; ++k) {
      const double d = std::min(lo + k * step, cam.distance);
      const auto p = ground(d);
      if (p && k > 0 && !prev_on_surface) {
        // From no surface (a nodata cell, off the map) onto it: the surface begins at an edge in
        // (prev, d], and the edge's face (docs/camera.md, nodata) meets every ray below it there.
        double a = prev, b = d;
        for (int it = 0; it < 60; ++it) {
          const double m = 0.5 * (a + b);
          (ground(m) ? b : a) = m;
        }
        const auto edge = ground(b);
        for (; next_row >= 0 && below_surface(next_row, b, edge); --next_row) {
          Hit& h = hits[std::size_t(next_row) * cam.width + c];
          h.d = b;
          h.rgb = edge->rgb;
        }
        prev = b;
      }
      prev_on_surface = bool(p);
      while (next_row >= 0 && below_surface(next_row, d, p)) {
        // Bisection on [prev, d]: prev above the surface for this row (or d is the first depth).
        double a = prev, b = d;
        if (k == 0 || below_surface(next_row, a, ground(a))) {
          b = a;
        } else {
          for (int it = 0; it < 60; ++it) {
            const double m = 0.5 * (a + b);
            (below_surface(next_row, m, ground(m)) ? b : a) = m;
          }
        }
        Hit& h = hits[std::size_t(next_row) * cam.width + c];
        h.d = b;
        h.rgb = ground(b)->rgb;
        --next_row;
      }
      if (d >= cam.distance) break;
      prev = d;
    }
  }
  return hits;
}

}  // namespace voxel::test::oracle
