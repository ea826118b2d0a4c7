#include "periodic.hpp"

#include <algorithm>

namespace voxel::ingest_detail {

namespace {

double phi(double t) { return 1.0 - t * t * t * (t * (t * 6 - 15) + 10); }
double psi(double t) { return t * (1 - t) * (1 - t) * (1 - t); }

struct EdgeFit {
  double e, a;
};

EdgeFit fit(double v0, double v1, double vm2, double vm1) {
  const double s_left = v1 - v0, s_right = vm1 - vm2;
  return {(v0 - vm1) - 0.5 * (s_left + s_right), 0.5 * (s_right - s_left)};
}

}  // namespace

int periodic_band(int width, int height) {
  const int b = std::max(4, std::min(width, height) / 4);
  return std::max(1, std::min(b, std::min(width, height) / 2));
}

void fix_line(float* line, int n, int stride, int band) {
  if (n < 4) return;
  band = std::max(1, std::min(band, n / 2));
  auto at = [&](int i) -> float& { return line[std::size_t(i) * stride]; };
  const EdgeFit f = fit(at(0), at(1), at(n - 2), at(n - 1));
  for (int k = 0; k < band; ++k) {
    const double t = double(k) / band;
    at(k) = float(at(k) - 0.5 * f.e * phi(t) + f.a * band * psi(t));
    at(n - 1 - k) = float(at(n - 1 - k) + 0.5 * f.e * phi(t) + f.a * band * psi(t));
  }
}

ColumnFix ColumnFix::from_edge_rows(const float* r0, const float* r1, const float* rm2, const float* rm1, int width,
                                    int height, int band) {
  ColumnFix c;
  c.height = height;
  c.band = std::max(1, std::min(band, height / 2));
  c.e.resize(width);
  c.a.resize(width);
  for (int i = 0; i < width; ++i) {
    const EdgeFit f = fit(r0[i], r1[i], rm2[i], rm1[i]);
    c.e[i] = f.e;
    c.a[i] = f.a;
  }
  if (height < 4) std::fill(c.e.begin(), c.e.end(), 0.0), std::fill(c.a.begin(), c.a.end(), 0.0);
  return c;
}

void ColumnFix::apply(float* row, int j) const {
  const int width = int(e.size());
  if (j < band) {
    const double t = double(j) / band, p = phi(t), q = band * psi(t);
    for (int i = 0; i < width; ++i) row[i] = float(row[i] - 0.5 * e[i] * p + a[i] * q);
  } else if (height - 1 - j < band) {
    const double t = double(height - 1 - j) / band, p = phi(t), q = band * psi(t);
    for (int i = 0; i < width; ++i) row[i] = float(row[i] + 0.5 * e[i] * p + a[i] * q);
  }
}

}  // namespace voxel::ingest_detail
