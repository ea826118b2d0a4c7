#pragma once
// What the sweep and the reference march share: the render context and the writers that put
// samples into the image. A "strip" is a range of output columns owned by one thread; with n x n
// supersampling it holds n sample columns per output column and n sample rows per output row.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "frame_pace.hpp"
#include "ground_line.hpp"
#include "level_view.hpp"
#include "voxel/core/image.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/texel.hpp"

namespace voxel {

struct RenderContext {
  const PinnedView* terrain;
  const Camera* camera;
  const View* view;
  const Scene* scene;
  const Quality* quality;
  int n = 1;                    // samples per pixel side
  double cam_x = 0, cam_y = 0;  // camera position, wrapped into the map when periodic
  std::vector<Pixel> sky;       // sky colour per sample row (H * n)
  Rgb fog_color{};
  double inv_fog2 = 0;            // 1 / fog_distance^2, 0 without fog
  double curvature = 0;           // kappa: ground at horizontal distance s cells drops kappa s^2 cells (z)
  std::vector<DepthStep> depths;  // the sweep's depth schedule (ground_line.hpp), every strip's
  FramePace* pace = nullptr;      // a budgeted render's pacing (frame_pace.hpp); null: the tolerance is fixed

  Pixel fogged(Pixel p, double d) const {
    if (inv_fog2 == 0) return p;
    const Rgb c = unpack_rgb(p);
    const double a = 1.0 - std::exp(-d * d * inv_fog2);
    auto mix = [&](std::uint8_t x, std::uint8_t y) { return std::uint8_t(x + (y - x) * a + 0.5); };
    return pack_rgb({mix(c.r, fog_color.r), mix(c.g, fog_color.g), mix(c.b, fog_color.b)});
  }
};

// Where a strip's samples go: a column-major buffer of 32-bit pixels (sample column after
// sample column, top row first, each after a few pad rows), the order the sweep writes them, so
// a span is a run of adjacent words instead of one cache line per row; finish() puts the strip
// into the row-major RGB image once (averaging n x n samples per pixel). The buffer is the
// thread's own and reused between renders: up to about 1 MB a strip (render.cpp), so that it
// stays in a core's L2 cache (docs/performance.md).
//
// Transpose: finish() walks the image row by row and the strip's columns across; a strip is at
// most a few hundred sample columns, so the cache lines of 16 rows of every column stay in L1
// between one row and the next and each line is read from L2 once.
// Unzeroed (every sample a strip shows is written first) and in huge pages when large, so that a
// fresh thread's first strip does not fault 4 KiB at a time (voxel/core/image.hpp).
struct StripBuffers {
  std::vector<Pixel, UninitializedAllocator<Pixel>> px;
  std::vector<float, UninitializedAllocator<float>> depth;
};

class StripWriter {
 public:
  // Output columns [c0, c1); sample columns [c0 n, c1 n) and sample rows [0, H n).
  // Copyable: a copy writes to the same buffers (the sweep's inner loop takes one by value, so
  // that the compiler keeps its fields in registers).
  StripWriter(const RenderContext& cx, Image& image, DepthImage* depth, int c0, int c1);

  // Rows [r0, r1) of sample column s in one colour at one depth: the classic span, r0 < r1.
  // Written in whole blocks of kBlock rows from r1 up, so the last block may also cover up to
  // kBlock - 1 rows above r0: the sweep's spans go up a column from its y-buffer, and every row
  // above a span is written later (by a further span or the sky), so those rows may hold anything
  // until then; above row 0 they land in the column's kBlock pad rows. One or two block stores a
  // span instead of a loop whose length, a few rows that vary from span to span, the branch
  // predictor misses.
  void span(int s, int r0, int r1, Pixel c, double d) {
    if (fog_) c = cx_->fogged(c, d);
    fill_up(column(s), r0, r1, c);
    if (dp_) fill_up(depth_column(s), r0, r1, float(d));
  }
  // Rows [r0, r1) blending from colour a at parameter t0 towards b, t rising by dt a row; depth
  // likewise from d0 by dd a row. Fixed point 16.16 so that a pixel costs a few additions.
  // Always inlined into the sweep, as blended_span (columns.hpp).
  [[gnu::always_inline]] void gradient_span(int s, int r0, int r1, Pixel a, Pixel b, double t0, double dt, double d0,
                                            double dd) {
    // Colours step the same way whether or not depth or fog is wanted, so that asking for depth
    // never changes the image. A step is at most 256 colour units a row: two samples that project
    // almost to the same row give a dt of up to 1e9 (the 1e-9 bound of blended_span, columns.hpp),
    // whose step would overflow 32 bits; with t0 in [0, 1] (the sweep's spans) a steeper step
    // saturates the same rows to 0 or 255, so the pixels are the same, and a span's sums stay
    // below 2^31.
    auto fixed = [](double v) { return std::int32_t(v * 65536.0); };
    std::int32_t c[3], step[3];
    for (int ch = 0; ch < 3; ++ch) {
      const int x = int(a >> (8 * ch) & 255), y = int(b >> (8 * ch) & 255);
      c[ch] = fixed(x + (y - x) * t0) + 32768;
      step[ch] = fixed(std::clamp((y - x) * dt, -256.0, 256.0));
    }
    auto clamp8 = [](std::int32_t v) { return Pixel(std::clamp(v >> 16, 0, 255)); };
    Pixel* p = column(s);
    for (int r = r0; r < r1; ++r) {
      p[r] = clamp8(c[0]) | clamp8(c[1]) << 8 | clamp8(c[2]) << 16;
      for (int ch = 0; ch < 3; ++ch) c[ch] += step[ch];
    }
    if (fog_)
      for (int r = r0; r < r1; ++r) p[r] = cx_->fogged(p[r], d0 + (r - r0) * dd);
    if (dp_)
      for (int r = r0; r < r1; ++r) depth_column(s)[r] = float(d0 + (r - r0) * dd);
  }
  // One sample (the reference march).
  void put(int s, int r, Rgb c, double d) {
    column(s)[r] = cx_->fogged(pack_rgb(c), d);
    if (dp_) depth_column(s)[r] = float(d);
  }
  // Rows [0, r1) of every sample column are sky (the sweep's lowest y-buffer entry). With one
  // sample per pixel finish() writes those rows into the image itself, row by row, and transposes
  // only the rows below (docs/performance.md); returns the rows it takes (0 with supersampling,
  // whose mean reads the samples).
  int sky_above(int r1) {
    sky_top_ = cx_->n == 1 ? r1 : 0;
    return sky_top_;
  }
  // Rows [r0, r1) of sample column s are sky.
  void sky_rows(int s, int r0, int r1) {
    if (r0 >= r1) return;
    std::copy(cx_->sky.begin() + r0, cx_->sky.begin() + r1, column(s) + r0);
    if (dp_) std::fill(depth_column(s) + r0, depth_column(s) + r1, INFINITY);
  }
  void sky(int s, int r) {
    column(s)[r] = cx_->sky[r];
    if (dp_) depth_column(s)[r] = INFINITY;
  }
  // Into the image (and depth image): each pixel the rounded mean of its n x n samples, its depth
  // the nearest sample's.
  void finish();

 private:
  static constexpr int kBlock = 16;  // rows a span's block store covers
  template <class T>
  static void fill_up(T* column, int r0, int r1, T v) {
    T block[kBlock];
    std::fill(block, block + kBlock, v);
    for (int r = r1; r > r0; r -= kBlock) std::memcpy(column + r - kBlock, block, sizeof block);
  }
  void transpose();
  // Column k of the buffers: kBlock pad rows, then the sample rows.
  Pixel* column(int s) { return px_ + kBlock + std::size_t(s - s0_) * stride_; }
  float* depth_column(int s) { return dp_ + kBlock + std::size_t(s - s0_) * stride_; }
  const RenderContext* cx_;
  Image* image_;
  DepthImage* depth_;
  int c0_, c1_, s0_, rows_;
  int sky_top_ = 0;     // sky_above()
  std::size_t stride_;  // rows_ + kBlock
  bool fog_;
  Pixel* px_;
  float* dp_;  // null without depth
};

// What a strip's render did: the depth steps the sweep took (the reference: surface evaluations),
// how many of them the sweep skipped as unable to draw, and the sample columns that drew terrain
// (RenderStats::terrain_columns).
struct StripSteps {
  std::uint64_t steps = 0, culled = 0, terrain_columns = 0;
};
// The classic front-to-back sweep over sample columns [s0, s1).
StripSteps sweep_strip(const RenderContext& cx, int s0, int s1, StripWriter& out);
// The exact image (reference): Lipschitz-safe march with Illinois false position, per sample column.
StripSteps reference_strip(const RenderContext& cx, int s0, int s1, double lipschitz, StripWriter& out);

// Whether the camera is below the surface at its own position (RenderStats::camera_below_terrain),
// read from what the render pinned: the sweep's texels at the level and sampling it reads at
// d_near, or the reference's exact surface. False off a non-periodic map or over a void.
bool sweep_camera_below(const RenderContext& cx);
bool reference_camera_below(const RenderContext& cx);

}  // namespace voxel
