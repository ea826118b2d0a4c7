#include "void_fill.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <vector>

#include "parallel.hpp"

namespace voxel::ingest_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

}  // namespace

Raster<float> fill_rows(const Raster<float>& win, int wa, int y0, int y1, int max_distance, std::int64_t& filled) {
  const int w = win.width, n = y1 - y0, off = y0 - wa;
  Raster<float> out(w, n);
  std::copy_n(win.v.begin() + std::ptrdiff_t(std::size_t(off) * w), out.v.size(), out.v.begin());
  if (max_distance <= 0) return out;
  const int N = max_distance;
  const double n2 = double(N) * N;

  // Nearest valid row (window index) per column for each output row, within N rows; -1 if none.
  std::vector<int> near(std::size_t(w) * n, -1);
  {
    std::vector<int> last(w, std::numeric_limits<int>::min() / 2);
    for (int r = 0; r < off + n; ++r) {
      for (int c = 0; c < w; ++c)
        if (!std::isnan(win.at(c, r))) last[c] = r;
      if (r >= off)
        for (int c = 0; c < w; ++c)
          if (r - last[c] <= N) near[std::size_t(r - off) * w + c] = last[c];
    }
    std::fill(last.begin(), last.end(), std::numeric_limits<int>::max() / 2);
    for (int r = win.height - 1; r >= off; --r) {
      for (int c = 0; c < w; ++c)
        if (!std::isnan(win.at(c, r))) last[c] = r;
      if (r < off + n)
        for (int c = 0; c < w; ++c) {
          int& best = near[std::size_t(r - off) * w + c];
          if (last[c] - r <= N && (best < 0 || last[c] - r < r - best)) best = last[c];
        }
    }
  }

  int diagonal_steps = 0;  // the largest t with 2 t^2 <= N^2
  while (2 * (diagonal_steps + 1) * (diagonal_steps + 1) <= N * N) ++diagonal_steps;
  static const int dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  std::atomic<std::int64_t> total{0};
  parallel_rows(n, [&](int ja, int jb) {
    std::vector<double> f(w), d(w), z(w + 1);
    std::vector<int> arg(w), v(w);
    std::int64_t count = 0;
    for (int j = ja; j < jb; ++j) {
      const int r = off + j;
      bool any_void = false;
      for (int c = 0; c < w && !any_void; ++c) any_void = std::isnan(win.at(c, r));
      if (!any_void) continue;
      for (int c = 0; c < w; ++c) {
        const int nr = near[std::size_t(j) * w + c];
        f[c] = nr < 0 ? kInf : double(nr - r) * (nr - r);
      }
      envelope(f, d, arg, v, z);
      for (int c = 0; c < w; ++c) {
        if (!std::isnan(win.at(c, r)) || !(d[c] <= n2)) continue;
        double sum = 0, weight = 0;
        const float* here = &win.at(c, r);
        for (const auto& dir : dirs) {
          const bool diagonal = dir[0] && dir[1];
          // Steps t with t x (1 or sqrt 2) <= N, inside the window.
          int tmax = diagonal ? diagonal_steps : N;
          if (dir[0] > 0) tmax = std::min(tmax, w - 1 - c);
          if (dir[0] < 0) tmax = std::min(tmax, c);
          if (dir[1] > 0) tmax = std::min(tmax, win.height - 1 - r);
          if (dir[1] < 0) tmax = std::min(tmax, r);
          const std::ptrdiff_t stride = dir[0] + std::ptrdiff_t(dir[1]) * w;
          for (int t = 1; t <= tmax; ++t) {
            const float zv = here[t * stride];
            if (std::isnan(zv)) continue;
            const double inv = 1.0 / (double(t) * t * (diagonal ? 2 : 1));
            sum += zv * inv;
            weight += inv;
            break;
          }
        }
        const int cn = arg[c];
        out.at(c, j) = weight > 0 ? float(sum / weight) : win.at(cn, near[std::size_t(j) * w + cn]);
        ++count;
      }
    }
    total += count;
  });
  filled += total;
  return out;
}

}  // namespace voxel::ingest_detail
