// Ground envelope along a path (see ground_envelope.hpp for why it bounds the ground).
#include "ground_envelope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>

#include "voxel/render/render.hpp"

namespace voxel::flyover {

GroundBound::GroundBound(const Terrain& terrain, double exaggeration)
    : terrain_(terrain), info_(terrain.info()), exaggeration_(exaggeration) {}

double GroundBound::code_to_cells(double code) const {
  return metres_to_cells(info_, info_.offset + info_.scale * code, exaggeration_);
}

int GroundBound::sample_code(long long i, long long j) {
  const long long w = info_.width, h = info_.height;
  if (info_.periodic) {
    i = ((i % w) + w) % w;
    j = ((j % h) + h) % h;
  } else {
    i = std::clamp(i, 0LL, w - 1);
    j = std::clamp(j, 0LL, h - 1);
  }
  const int ts = info_.tile_size;
  const long long tx = i / ts, ty = j / ts, key = ty * 1000003LL + tx;
  std::shared_ptr<const Tile> tile;
  for (std::size_t k = 0; k < recent_key_.size(); ++k)
    if (recent_key_[k] == key) tile = recent_[k];
  if (!tile) {
    tile = terrain_.tile(0, int(tx), int(ty));
    if (recent_.size() >= 16) {  // keep memory small on long paths over big datasets
      recent_.erase(recent_.begin());
      recent_key_.erase(recent_key_.begin());
    }
    recent_.push_back(tile);
    recent_key_.push_back(key);
  }
  return tile->code[std::size_t(j - ty * ts) * tile->w + std::size_t(i - tx * ts)];
}

double GroundBound::map_max() const {
  // The manifest's height range when it is one; else every code the samples can hold.
  if (std::isfinite(info_.max_m) && std::isfinite(info_.min_m) && info_.max_m >= info_.min_m)
    return metres_to_cells(info_, info_.max_m, exaggeration_);
  return std::max(code_to_cells(0), code_to_cells(double((1 << info_.bits) - 1)));
}

double GroundBound::map_min() const {
  if (std::isfinite(info_.max_m) && std::isfinite(info_.min_m) && info_.max_m >= info_.min_m)
    return metres_to_cells(info_, info_.min_m, exaggeration_);
  return std::min(code_to_cells(0), code_to_cells(double((1 << info_.bits) - 1)));
}

double GroundBound::max_over_box(double x0, double y0, double x1, double y1) {
  // A box of more than kMaxBoxSamples samples (a long path sampled sparsely) is bounded by the
  // whole map's maximum instead: safe, more conservative, and the cost of a box stays bounded.
  const double lo_x = std::min(x0, x1), hi_x = std::max(x0, x1), lo_y = std::min(y0, y1), hi_y = std::max(y0, y1);
  if (!((hi_x - lo_x + 2) * (hi_y - lo_y + 2) <= double(kMaxBoxSamples))) return map_max();
  // Bilinear patch (i, j) spans sample centres i + 0.5 .. i + 1.5; a point x lies in patch
  // floor(x - 0.5), whose corner samples are that index and the next.
  long long i0 = (long long)std::floor(lo_x - 0.5);
  long long i1 = (long long)std::floor(hi_x - 0.5) + 1;
  long long j0 = (long long)std::floor(lo_y - 0.5);
  long long j1 = (long long)std::floor(hi_y - 0.5) + 1;
  double off_map = -1e300;  // the base, when the box reaches off a bounded map
  if (!info_.periodic) {
    const long long w = info_.width, h = info_.height;
    if (i0 < 0 || j0 < 0 || i1 > w - 1 || j1 > h - 1) off_map = map_min();
    i0 = std::max(i0, 0LL), j0 = std::max(j0, 0LL), i1 = std::min(i1, w - 1), j1 = std::min(j1, h - 1);
    if (i0 > i1 || j0 > j1) return off_map;
  }
  int lo = 1 << 30, hi = -1;
  for (long long j = j0; j <= j1; ++j)
    for (long long i = i0; i <= i1; ++i) {
      const int c = sample_code(i, j);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  // max of both ends: correct whatever the sign of the manifest's scale
  return std::max({code_to_cells(lo), code_to_cells(hi), off_map});
}

double GroundEnvelope::interpolate(const std::vector<double>& value, double t) const {
  const std::size_t n = value.size();
  if (n == 1 || t1 <= t0) return value.front();
  const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) * double(n - 1);
  const std::size_t i = std::min(std::size_t(u), n - 2);
  const double f = u - double(i);
  return value[i] + f * (value[i + 1] - value[i]);
}

namespace {

// Mean of v over the samples k with |s_k - s_j| <= half, for each j (s non-decreasing). Prefix
// sums are taken relative to v[0] to keep rounding small.
std::vector<double> box_mean(const std::vector<double>& v, const std::vector<double>& s, double half) {
  const std::size_t n = v.size();
  std::vector<double> prefix(n + 1, 0.0), out(n);
  for (std::size_t j = 0; j < n; ++j) prefix[j + 1] = prefix[j] + (v[j] - v[0]);
  std::size_t lo = 0, hi = 0;
  for (std::size_t j = 0; j < n; ++j) {
    while (s[lo] < s[j] - half) ++lo;
    while (hi < n && s[hi] <= s[j] + half) ++hi;
    out[j] = v[0] + (prefix[hi] - prefix[lo]) / double(hi - lo);
  }
  return out;
}

}  // namespace

GroundEnvelope ground_envelope(const std::vector<std::array<double, 2>>& xy, double t0, double t1, double window_cells,
                               GroundBound& bound) {
  const std::size_t n = xy.size();
  // Per piece j (between samples j and j+1): the bound over its bounding box, padded for the curve's
  // bulge off the chord (tiny at the sample spacing used) and a little rounding.
  std::vector<double> piece(n - 1), s(n, 0.0);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double step = std::hypot(xy[j + 1][0] - xy[j][0], xy[j + 1][1] - xy[j][1]);
    const double pad = 0.05 + 0.1 * step;
    piece[j] = bound.max_over_box(std::min(xy[j][0], xy[j + 1][0]) - pad, std::min(xy[j][1], xy[j + 1][1]) - pad,
                                  std::max(xy[j][0], xy[j + 1][0]) + pad, std::max(xy[j][1], xy[j + 1][1]) + pad);
    s[j + 1] = s[j] + step;
  }
  std::vector<double> floor_at(n);
  for (std::size_t j = 0; j < n; ++j)
    floor_at[j] = std::max(j > 0 ? piece[j - 1] : -1e300, j + 1 < n ? piece[j] : -1e300);

  // Running maximum over |s_k - s_j| <= W (both window ends move forward: a monotone deque).
  std::vector<double> run_max(n);
  std::deque<std::size_t> dq;
  std::size_t next = 0;
  for (std::size_t j = 0; j < n; ++j) {
    while (next < n && s[next] <= s[j] + window_cells) {
      while (!dq.empty() && floor_at[dq.back()] <= floor_at[next]) dq.pop_back();
      dq.push_back(next++);
    }
    while (s[dq.front()] < s[j] - window_cells) dq.pop_front();
    run_max[j] = floor_at[dq.front()];
  }
  // Two moving means over +-W/2 each (a triangular kernel of reach W, so the envelope has a
  // continuous slope): every value they average is a maximum over a window holding sample j.
  GroundEnvelope e;
  e.t0 = t0;
  e.t1 = t1;
  e.value = box_mean(box_mean(run_max, s, window_cells / 2), s, window_cells / 2);
  for (std::size_t j = 0; j < n; ++j) e.value[j] = std::max(e.value[j], floor_at[j]);  // last-ulp guard
  // The smoothed ground: bilinear heights at the samples (off a bounded map: the bound there).
  std::vector<double> ground(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double g = terrain_height_cells(bound.terrain(), xy[j][0], xy[j][1], bound.exaggeration());
    ground[j] = std::isfinite(g) ? g : floor_at[j];
  }
  e.mean = box_mean(box_mean(ground, s, window_cells / 2), s, window_cells / 2);
  return e;
}

}  // namespace voxel::flyover
