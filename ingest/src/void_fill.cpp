#include "void_fill.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace voxel::ingest_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kInfF = std::numeric_limits<float>::infinity();

// Squared distance along the row to the nearest "parabola" c' minimising (c - c')^2 + f(c')
// (Felzenszwalb & Huttenlocher 2012, lower envelope of parabolas); f = kInf where no source.
void envelope(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& arg, std::vector<int>& v,
              std::vector<double>& z) {
  const int n = int(f.size());
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    double s;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola is lower everywhere
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d.begin(), d.end(), kInf);
    std::fill(arg.begin(), arg.end(), -1);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q] = dq * dq + f[v[j]];
    arg[q] = v[j];
  }
}

// Nearest valid sample (window index) of every window sample within `max_distance`, -1 if none.
std::vector<std::int64_t> nearest_valid(const Raster<float>& win, int max_distance) {
  const int w = win.width, h = win.height;
  const double n2 = double(max_distance) * max_distance;
  // Per column, the nearest valid row above or below (window row), -1 if none in the window.
  std::vector<int> near(std::size_t(w) * h, -1);
  for (int c = 0; c < w; ++c) {
    int last = -1;
    for (int r = 0; r < h; ++r) {
      if (!std::isnan(win.at(c, r))) last = r;
      near[std::size_t(r) * w + c] = last;
    }
    last = -1;
    for (int r = h - 1; r >= 0; --r) {
      if (!std::isnan(win.at(c, r))) last = r;
      int& best = near[std::size_t(r) * w + c];
      if (last >= 0 && (best < 0 || last - r < r - best)) best = last;
    }
  }
  std::vector<std::int64_t> nearest(std::size_t(w) * h, -1);
  std::vector<double> f(w), d(w), z(w + 1);
  std::vector<int> arg(w), v(w);
  for (int r = 0; r < h; ++r) {
    bool any_void = false;
    for (int c = 0; c < w && !any_void; ++c) any_void = std::isnan(win.at(c, r));
    if (!any_void) continue;
    for (int c = 0; c < w; ++c) {
      const int nr = near[std::size_t(r) * w + c];
      f[c] = nr < 0 ? kInf : double(nr - r) * (nr - r);
    }
    envelope(f, d, arg, v, z);
    for (int c = 0; c < w; ++c)
      if (std::isnan(win.at(c, r)) && d[c] <= n2)
        nearest[std::size_t(r) * w + c] = std::int64_t(near[std::size_t(r) * w + arg[c]]) * w + arg[c];
  }
  return nearest;
}

// Successive over-relaxation of the 5-point Laplace equation on the samples `fill` of `val`
// (NaN elsewhere is Neumann: skipped); valid samples stay fixed.
void relax(std::vector<float>& val, int w, int h, const std::vector<std::int64_t>& fill, int max_distance) {
  float lo = kInfF, hi = -kInfF;
  for (float x : val)
    if (!std::isnan(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  const double tolerance = 1e-6 * std::max(1.0, double(hi) - double(lo));
  // The optimal factor for a square of side L = 2 N + 1, the widest fillable void.
  const double side = 2.0 * max_distance + 1;
  const double omega = 2.0 / (1.0 + std::sin(std::numbers::pi / (side + 1)));
  const int max_sweeps = 100 + 40 * int(side);
  const std::size_t n = std::size_t(w) * h;
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    double change = 0;
    for (const std::int64_t k : fill) {
      const int c = int(k % w);
      double sum = 0;
      int count = 0;
      auto add = [&](std::int64_t q) {
        const float x = val[std::size_t(q)];
        if (!std::isnan(x)) {
          sum += x;
          ++count;
        }
      };
      if (c > 0) add(k - 1);
      if (c + 1 < w) add(k + 1);
      if (k >= w) add(k - w);
      if (std::size_t(k + w) < n) add(k + w);
      if (count == 0) continue;
      const double old = val[std::size_t(k)];
      const double next = old + omega * (sum / count - old);
      val[std::size_t(k)] = float(next);
      change = std::max(change, std::abs(next - old));
    }
    if (change < tolerance) break;
  }
}

}  // namespace

Raster<float> fill_rows(const Raster<float>& win, int wa, int y0, int y1, int max_distance,
                        const EnclosedVoids& enclosed, std::int64_t& filled) {
  const int w = win.width, n = y1 - y0, off = y0 - wa;
  Raster<float> out(w, n);
  std::copy_n(win.v.begin() + std::ptrdiff_t(std::size_t(off) * w), out.v.size(), out.v.begin());
  if (max_distance <= 0) return out;
  bool any = false;
  for (int r = 0; r < win.height && !any; ++r) any = enclosed.any_in_rows(wa + r, wa + r + 1);
  if (!any) return out;

  const std::vector<std::int64_t> nearest = nearest_valid(win, max_distance);
  std::vector<float> val = win.v;
  std::vector<std::int64_t> fill;
  for (int r = 0; r < win.height; ++r)
    for (int c = 0; c < w; ++c) {
      const std::int64_t k = std::int64_t(r) * w + c;
      if (nearest[std::size_t(k)] < 0 || !enclosed.enclosed(c, wa + r)) continue;
      fill.push_back(k);
      val[std::size_t(k)] = win.v[std::size_t(nearest[std::size_t(k)])];  // the starting guess
    }
  if (fill.empty()) return out;
  relax(val, w, win.height, fill, max_distance);
  std::int64_t count = 0;
  for (const std::int64_t k : fill) {
    const int r = int(k / w);
    if (r < off || r >= off + n) continue;
    out.at(int(k % w), r - off) = val[std::size_t(k)];
    ++count;
  }
  filled += count;
  return out;
}

}  // namespace voxel::ingest_detail
