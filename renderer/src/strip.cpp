#include "strip.hpp"

#include "transpose.hpp"

#include <cstring>
#include <type_traits>

namespace voxel {

namespace {

// The calling thread's strip buffers, grown as needed and reused by every later strip (no
// allocation or page fault per strip). A strip runs start to end on one thread. Strips larger
// than kKeep (huge images with many samples per pixel) use a second pair that finish() frees, so
// a thread does not hold on to them.
constexpr std::size_t kKeep = std::size_t(1) << 20;  // samples (4 MB of pixels)
thread_local StripBuffers t_buffers, t_large;

// n pixels of colour c at out (3 bytes each), 16 at a time from a 48-byte pattern; exactly those
// bytes (the next belong to another strip or lie past the image).
void fill_rgb(std::uint8_t* out, int n, Pixel c) {
  std::uint8_t pattern[48];
  for (int i = 0; i < 16; ++i) std::memcpy(pattern + 3 * i, &c, 3);
  int i = 0;
  for (; i + 16 <= n; i += 16) std::memcpy(out + 3 * i, pattern, sizeof pattern);
  std::memcpy(out + 3 * i, pattern, std::size_t(3) * (n - i));
}

}  // namespace

StripWriter::StripWriter(const RenderContext& cx, Image& image, DepthImage* depth, int c0, int c1)
    : cx_(&cx),
      image_(&image),
      depth_(depth),
      c0_(c0),
      c1_(c1),
      s0_(c0 * cx.n),
      rows_(image.height * cx.n),
      stride_(std::size_t(rows_) + kBlock),
      fog_(cx.inv_fog2 != 0) {
  const std::size_t samples = std::size_t(c1 - c0) * cx.n * stride_;
  StripBuffers* b = samples > kKeep ? &t_large : &t_buffers;
  if (b->px.size() < samples) b->px.resize(samples);
  if (depth && b->depth.size() < samples) b->depth.resize(samples);
  px_ = b->px.data();
  dp_ = depth ? b->depth.data() : nullptr;
}

void StripWriter::finish() {
  transpose();
  if (px_ == t_large.px.data()) t_large = StripBuffers{};
}

void StripWriter::transpose() {
  const int n = cx_->n, columns = c1_ - c0_, h = image_->height;
  if (n == 1) {
    const int top = sky_top_;  // rows [0, top) are sky in every column: written row by row
    for (int r = 0; r < top; ++r) fill_rgb(image_->pixel(c0_, r), columns, cx_->sky[r]);
    transpose_to_rgb(column(s0_) + top, stride_, columns, h - top, image_->pixel(c0_, top),
                     std::size_t(image_->width) * 3);
    if (depth_)
      for (int r = 0; r < h; ++r) {
        float* od = depth_->depth.data() + std::size_t(r) * depth_->width + c0_;
        for (int k = 0; k < columns; ++k) od[k] = r < top ? INFINITY : depth_column(s0_ + k)[r];
      }
    return;
  }
  if (n == 2) {
    // 2 x 2 samples per pixel (`high`): the rounded mean of four, (sum + 2) >> 2 per channel, in
    // place down the first of each pair of sample columns (row r is written after rows 2r and
    // 2r + 1 are read, and rows below r were read before), then the n = 1 transpose over those.
    for (int k = 0; k < columns; ++k) {
      Pixel* a = column(s0_ + 2 * k);
      const Pixel* b = a + stride_;
      for (int r = 0; r < h; ++r) {
        const Pixel p0 = a[2 * r], p1 = a[2 * r + 1], p2 = b[2 * r], p3 = b[2 * r + 1];
        // R and B in 16-bit lanes, G alone: each sum at most 4 x 255 + 2 < 2^10.
        const std::uint32_t rb = (p0 & 0xFF00FF) + (p1 & 0xFF00FF) + (p2 & 0xFF00FF) + (p3 & 0xFF00FF) + 0x20002;
        const std::uint32_t g = (p0 & 0xFF00) + (p1 & 0xFF00) + (p2 & 0xFF00) + (p3 & 0xFF00) + 0x200;
        a[r] = (rb >> 2 & 0xFF00FF) | (g >> 2 & 0xFF00);
      }
    }
    transpose_to_rgb(column(s0_), 2 * stride_, columns, h, image_->pixel(c0_, 0), std::size_t(image_->width) * 3);
  } else {
    // n x n samples per pixel: channel sums two lanes a word (R and B in 16-bit lanes of one word, G
    // alone), at most 64 x 255 < 2^16 per lane; the rounded mean (sum + n^2 / 2) / n^2 by a
    // multiply-shift that is exact for sums below 2^16.
    const std::uint32_t n2 = std::uint32_t(n * n), half = n2 / 2;
    const std::uint64_t inverse = (std::uint64_t(1) << 32) / n2 + 1;
    auto mean = [&](std::uint32_t sum) { return std::uint32_t(((sum + half) * inverse) >> 32); };
    const std::size_t stride = std::size_t(image_->width) * 3;
    for (int k = 0; k < columns; ++k) {
      const Pixel* column0 = column(s0_ + k * n);
      std::uint8_t* o = image_->pixel(c0_ + k, 0);
      for (int r = 0; r < h; ++r, o += stride) {
        std::uint32_t rb = 0, g = 0;
        const Pixel* p = column0 + std::size_t(r) * n;
        for (int a = 0; a < n; ++a, p += stride_)
          for (int b = 0; b < n; ++b) {
            rb += p[b] & 0xFF00FF;
            g += p[b] & 0xFF00;
          }
        o[0] = std::uint8_t(mean(rb & 0xFFFF));
        o[1] = std::uint8_t(mean(g >> 8));
        o[2] = std::uint8_t(mean(rb >> 16));
      }
    }
  }
  if (depth_)
    for (int k = 0; k < columns; ++k)
      for (int r = 0; r < h; ++r) {
        float nearest = INFINITY;
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b)
            nearest = std::min(nearest, depth_column(s0_ + k * n + a)[std::size_t(r) * n + b]);
        depth_->depth[std::size_t(r) * depth_->width + c0_ + k] = nearest;
      }
}

}  // namespace voxel
