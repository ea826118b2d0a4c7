#pragma once
// The sweep's inner loop eight columns at a time (AVX2), for reads on a level in one array or a
// run in one tile, nearest or bilinear. Per group of eight neighbouring columns: read
// their samples (gathers: the height codes, and the colours where the span needs them before it is
// drawn, i.e. bilinear or blended), project them (in double, as the scalar loop does), compare with
// their y-buffer entries, raise the y-buffer, draw the spans of those that draw one by one (without
// blending, after every group of the run has been read: sweep_line_avx2); blending, keep every
// column's sample as its previous one (columns.hpp). Same pixels as the scalar loop: each lane does
// the scalar loop's operations in the same order (no FMA: the functions are compiled for "avx2"
// without "fma", so a multiply and an add stay two roundings).
//
// Why it pays: on a large dataset most reads miss the caches, and the scalar loop, whose every
// drawing column is a branch the predictor misses, keeps few of them in flight; a gather keeps
// eight, and a pass over the run with no branch on a read keeps those of several groups. Bilinear
// and blended, the four reads and the colour blend are most of a step, and eight lanes do them at
// once. docs/performance.md has the measured gains.
#include <cstdint>
#include <type_traits>
#include <vector>

#include "columns.hpp"
#include "sampler.hpp"
#include "strip.hpp"
#include "voxel/render/sweep_simd.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#define VOXEL_SWEEP_AVX2 1
#endif

namespace voxel {

#if VOXEL_SWEEP_AVX2

// The CPU has AVX2 and the loop is allowed (sweep_simd.hpp).
inline bool use_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes && sweep_simd();
}

[[gnu::target("avx2")]] inline __m256i wide_clamp(__m256i v, std::int64_t n) {
  return _mm256_min_epi32(_mm256_max_epi32(v, _mm256_setzero_si256()), _mm256_set1_epi32(int(n - 1)));
}
// Texel indices of eight columns from their sample indices (i, j) (int32 lanes), as the reader's
// at() computes them. Only for levels and tiles of fewer than 2^31 texels (wide_ok()).
template <bool kBilinear>
[[gnu::target("avx2")]] inline __m256i wide_index(const WrapReader<kBilinear>& r, __m256i i, __m256i j) {
  const __m256i wi = _mm256_and_si256(i, _mm256_set1_epi32(int(r.wmask)));
  const __m256i hj = _mm256_and_si256(j, _mm256_set1_epi32(int(r.hmask)));
  return _mm256_or_si256(_mm256_sll_epi32(hj, _mm_cvtsi32_si128(r.shift)), wi);
}
template <bool kBilinear>
[[gnu::target("avx2")]] inline __m256i wide_index(const ClampReader<kBilinear>& r, __m256i i, __m256i j) {
  const __m256i pad = _mm256_set1_epi32(kClampPad);
  i = wide_clamp(_mm256_sub_epi32(i, pad), r.w);
  j = wide_clamp(_mm256_sub_epi32(j, pad), r.h);
  return _mm256_add_epi32(_mm256_mullo_epi32(j, _mm256_set1_epi32(int(r.w))), i);
}
template <bool kBilinear, bool kPeriodic>
[[gnu::target("avx2")]] inline __m256i wide_index(const OneTileReader<kBilinear, kPeriodic>& r, __m256i i, __m256i j) {
  if constexpr (!kPeriodic) {
    const __m256i pad = _mm256_set1_epi32(kClampPad);
    i = wide_clamp(_mm256_sub_epi32(i, pad), r.w);
    j = wide_clamp(_mm256_sub_epi32(j, pad), r.h);
  }
  const __m256i mask = _mm256_set1_epi32(int(r.mask));
  return _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(j, mask), _mm256_set1_epi32(int(r.stride))),
                          _mm256_and_si256(i, mask));
}

// The readers wide_index() knows, also inside a Shifted.
template <class Reader>
struct Wide : std::false_type {};
template <bool kBilinear>
struct Wide<WrapReader<kBilinear>> : std::true_type {};
template <bool kBilinear>
struct Wide<ClampReader<kBilinear>> : std::true_type {};
template <bool kBilinear, bool kPeriodic>
struct Wide<OneTileReader<kBilinear, kPeriodic>> : std::true_type {};
template <class Reader>
struct Wide<Shifted<Reader>> : Wide<Reader> {};

template <class Reader>
const Reader& base_reader(const Reader& r) {
  return r;
}
template <class Reader>
const Reader& base_reader(const Shifted<Reader>& r) {
  return r.reader;
}
template <class Reader>
int reader_shift(const Reader&) {
  return 0;
}
template <class Reader>
int reader_shift(const Shifted<Reader>& r) {
  return r.shift;
}

// Texel indices must fit int32 lanes.
template <class Reader>
bool wide_ok(const Reader& r) {
  constexpr std::int64_t kLanes = std::int64_t(1) << 31;
  if constexpr (requires { r.mask; })  // one tile
    return (r.mask + 1) * r.stride < kLanes && r.w < kLanes && r.h < kLanes;
  else if constexpr (requires { r.wmask; })  // a periodic map
    return (r.wmask + 1) * (r.hmask + 1) < kLanes;
  else
    return r.w * r.h < kLanes;
}

// Eight columns' positions x0 + k dx: columns k, k+2, k+4, k+6 in `even`, k+1, k+3, ... in `odd`,
// so that the high halves of the two (the integer parts, x >> 32) interleave into eight lanes in
// column order. Stepped by 8 dx: the scalar loop's x0 + k dx exactly (int64, no overflow).
struct WidePositions {
  __m256i even, odd, step;
  [[gnu::target("avx2")]] WidePositions(std::int64_t x0, std::int64_t dx, int k) {
    const std::int64_t x = x0 + std::int64_t(k) * dx;
    even = _mm256_setr_epi64x(x, x + 2 * dx, x + 4 * dx, x + 6 * dx);
    odd = _mm256_add_epi64(even, _mm256_set1_epi64x(dx));
    step = _mm256_set1_epi64x(8 * dx);
  }
  [[gnu::target("avx2")]] __m256i integer_parts() const {
    return _mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xAA);
  }
  [[gnu::target("avx2")]] void next() {
    even = _mm256_add_epi64(even, step);
    odd = _mm256_add_epi64(odd, step);
  }
};

// The fractions of eight columns' positions (the low halves, x - floor(x)) in float, rounded as
// FixedLine::at() rounds them: hi 2^16 + lo is exact, so the one rounding of the sum is float()'s.
[[gnu::target("avx2")]] inline __m256 wide_fractions(const WidePositions& x) {
  const __m256i low = _mm256_blend_epi32(x.even, _mm256_slli_epi64(x.odd, 32), 0xAA);
  const __m256 hi = _mm256_cvtepi32_ps(_mm256_srli_epi32(low, 16));
  const __m256 lo = _mm256_cvtepi32_ps(_mm256_and_si256(low, _mm256_set1_epi32(0xFFFF)));
  return _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(hi, _mm256_set1_ps(65536.0f)), lo),
                       _mm256_set1_ps(float(1.0 / FixedLine::kOne)));
}

// Eight columns' samples: their height codes and, where wanted, their colours, as the scalar
// readers make them (Bilerp in sampler.hpp: the same operations in the same order).
struct WideSample {
  __m256 code;
  __m256i color;
};
[[gnu::target("avx2")]] inline __m256i wide_channel(__m256i color, int shift) {
  return _mm256_and_si256(_mm256_srli_epi32(color, shift), _mm256_set1_epi32(255));
}
// 64-bit lanes 0 2 1 3.
[[gnu::target("avx2")]] inline __m256d wide_in_order(__m256 v) {
  return _mm256_permute4x64_pd(_mm256_castps_pd(v), _MM_SHUFFLE(3, 1, 2, 0));
}

// Eight texels' codes and colours: two gathers of four whole texels, half the elements of a code
// and a colour gather of eight each (docs/performance.md).
[[gnu::target("avx2")]] inline void wide_texels(const Texel* texels, __m256i index, __m256& code, __m256i& color) {
  const auto* words = reinterpret_cast<const long long*>(texels);
  const __m256 lo = _mm256_castsi256_ps(_mm256_i32gather_epi64(words, _mm256_castsi256_si128(index), 8));
  const __m256 hi = _mm256_castsi256_ps(_mm256_i32gather_epi64(words, _mm256_extracti128_si256(index, 1), 8));
  // (colour, code) pairs of columns 0-3 and 4-7, split into columns 0 1 4 5 | 2 3 6 7, reordered.
  color = _mm256_castpd_si256(wide_in_order(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0))));
  code = _mm256_castpd_ps(wide_in_order(_mm256_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1))));
}

// (colour, code) pairs of columns 0 2 1 3 and 4 6 5 7 (64-bit lanes) split into codes and colours
// in column order.
[[gnu::target("avx2")]] inline void wide_split(__m256i lo, __m256i hi, __m256& code, __m256i& color) {
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  const __m256 l = _mm256_castsi256_ps(lo), h = _mm256_castsi256_ps(hi);
  color = _mm256_permutevar8x32_epi32(_mm256_castps_si256(_mm256_shuffle_ps(l, h, _MM_SHUFFLE(2, 0, 2, 0))), order);
  code = _mm256_permutevar8x32_ps(_mm256_shuffle_ps(l, h, _MM_SHUFFLE(3, 1, 3, 1)), order);
}

// Eight columns' texels at `index` and the texels after them in memory (a bilinear read's right
// neighbours away from an edge), one 16-byte load a column: cheaper than two gathers. Always
// inlined, as blended_span (columns.hpp).
[[gnu::target("avx2"), gnu::always_inline]] inline void wide_texel_pairs(const Texel* texels, __m256i index,
                                                                         __m256& code0, __m256i& color0, __m256& code1,
                                                                         __m256i& color1) {
  alignas(32) int at[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(at), index);
  __m256i p[4];  // columns 2k and 2k + 1: 64-bit lanes t t' | u u'
  for (int k = 0; k < 4; ++k)
    p[k] = _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(texels + at[2 * k + 1]),
                               reinterpret_cast<const __m128i*>(texels + at[2 * k]));
  const __m256i p01 = p[0], p23 = p[1], p45 = p[2], p67 = p[3];
  wide_split(_mm256_unpacklo_epi64(p01, p23), _mm256_unpacklo_epi64(p45, p67), code0, color0);
  wide_split(_mm256_unpackhi_epi64(p01, p23), _mm256_unpackhi_epi64(p45, p67), code1, color1);
}

template <bool kBilinear, bool kColor, class Reader>
[[gnu::target("avx2")]] inline WideSample wide_sample(const Reader& r, const WidePositions& x, const WidePositions& y,
                                                      __m256i& index) {
  const __m256i i = x.integer_parts(), j = y.integer_parts();
  index = wide_index(r, i, j);
  WideSample out{};
  if constexpr (!kBilinear) {
    if constexpr (kColor)
      wide_texels(r.texels, index, out.code, out.color);
    else
      out.code = _mm256_i32gather_ps(&r.texels[0].code, index, 8);  // a texel's code, 8 bytes apart
  } else {
    const __m256i one = _mm256_set1_epi32(1);
    const __m256i ib = wide_index(r, _mm256_add_epi32(i, one), j), ic = wide_index(r, i, _mm256_add_epi32(j, one));
    const __m256i id = wide_index(r, _mm256_add_epi32(i, one), _mm256_add_epi32(j, one));
    const __m256 ax = wide_fractions(x), ay = wide_fractions(y);
    __m256 a, b, c, d;
    __m256i ca, cb, cc, cd;
    const __m256i next = _mm256_and_si256(_mm256_cmpeq_epi32(ib, _mm256_add_epi32(index, one)),
                                          _mm256_cmpeq_epi32(id, _mm256_add_epi32(ic, one)));
    if (_mm256_movemask_ps(_mm256_castsi256_ps(next)) == 0xFF) {  // b and d follow a and c in memory
      wide_texel_pairs(r.texels, index, a, ca, b, cb);
      wide_texel_pairs(r.texels, ic, c, cc, d, cd);
    } else {  // a column at an edge (wrap, clamp)
      wide_texels(r.texels, index, a, ca);
      wide_texels(r.texels, ib, b, cb);
      wide_texels(r.texels, ic, c, cc);
      wide_texels(r.texels, id, d, cd);
    }
    const __m256 top = _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), ax));
    const __m256 bottom = _mm256_add_ps(c, _mm256_mul_ps(_mm256_sub_ps(d, c), ax));
    out.code = _mm256_add_ps(top, _mm256_mul_ps(_mm256_sub_ps(bottom, top), ay));
    if constexpr (kColor) {  // color_of(Bilerp): weights of 1/256 cell, one rounding per channel
      const __m256i n = _mm256_set1_epi32(256);
      const __m256i wx = _mm256_cvttps_epi32(_mm256_mul_ps(ax, _mm256_set1_ps(256.0f)));
      const __m256i wy = _mm256_cvttps_epi32(_mm256_mul_ps(ay, _mm256_set1_ps(256.0f)));
      const __m256i vx = _mm256_sub_epi32(n, wx), vy = _mm256_sub_epi32(n, wy);
      const __m256i w00 = _mm256_mullo_epi32(vx, vy), w10 = _mm256_mullo_epi32(wx, vy);
      const __m256i w01 = _mm256_mullo_epi32(vx, wy), w11 = _mm256_mullo_epi32(wx, wy);
      for (int shift = 0; shift < 24; shift += 8) {
        __m256i sum = _mm256_add_epi32(_mm256_mullo_epi32(w00, wide_channel(ca, shift)),
                                       _mm256_mullo_epi32(w10, wide_channel(cb, shift)));
        sum = _mm256_add_epi32(sum, _mm256_mullo_epi32(w01, wide_channel(cc, shift)));
        sum = _mm256_add_epi32(sum, _mm256_mullo_epi32(w11, wide_channel(cd, shift)));
        sum = _mm256_srli_epi32(_mm256_add_epi32(sum, _mm256_set1_epi32(32768)), 16);
        out.color = _mm256_or_si256(out.color, _mm256_slli_epi32(sum, shift));
      }
    }
  }
  return out;
}

// Projection::edge() of four lanes, and top_row() of them: ceil(max(min(edge, empty), 0)) (min
// returns empty for a NaN edge).
[[gnu::target("avx2")]] inline __m256d wide_edge(const Projection& p, __m128 code) {
  return _mm256_add_pd(_mm256_set1_pd(p.a), _mm256_mul_pd(_mm256_set1_pd(p.b), _mm256_cvtps_pd(code)));
}
[[gnu::target("avx2")]] inline __m128i wide_top_row(__m256d edge, __m128i empty) {
  const __m256d below = _mm256_max_pd(_mm256_min_pd(edge, _mm256_cvtepi32_pd(empty)), _mm256_setzero_pd());
  return _mm256_cvttpd_epi32(_mm256_ceil_pd(below));
}

// One group's read, projection and raised y-buffer: the first half of the loop's body.
struct WideStep {
  __m256i index, top, empty;
  __m256d edge_lo, edge_hi;
  WideSample t;
  unsigned draw;  // the lanes that draw a span
};
template <bool kColor, class Reader>
[[gnu::target("avx2")]] inline WideStep wide_step(const Reader& r, const Projection& p, const WidePositions& x,
                                                  const WidePositions& y, int* ybuf, int& filled) {
  constexpr bool kBilinear = std::is_same_v<typename Reader::Sample, Bilerp>;
  WideStep s;
  s.t = wide_sample<kBilinear, kColor>(r, x, y, s.index);  // read
  s.empty = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ybuf));
  s.edge_lo = wide_edge(p, _mm256_castps256_ps128(s.t.code));  // project
  s.edge_hi = wide_edge(p, _mm256_extractf128_ps(s.t.code, 1));
  s.top = _mm256_setr_m128i(wide_top_row(s.edge_lo, _mm256_castsi256_si128(s.empty)),
                            wide_top_row(s.edge_hi, _mm256_extracti128_si256(s.empty, 1)));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(ybuf), s.top);  // raise the y-buffer
  const __m256i draws = _mm256_cmpgt_epi32(s.empty, s.top);
  const __m256i fills = _mm256_and_si256(draws, _mm256_cmpeq_epi32(s.top, _mm256_setzero_si256()));
  filled += __builtin_popcount(unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(fills))));
  s.draw = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(draws)));
  return s;
}

// A group's spans between the two passes below: rows, and the colours (bilinear) or the texels'
// indices (nearest: a colour is read for a drawing column only).
struct alignas(32) GroupSpans {
  int top[8], empty[8];
  Pixel color[8];
  unsigned draw;
};

// Columns [k0, k1) in groups of eight; returns the first column not done (the scalar loop takes
// the rest). `open` counts the columns not yet full.
// Without blending, in two passes: every group read, projected and its y-buffer raised first,
// the spans noted; then the spans drawn. Whether a group draws depends on its read, and taken
// group by group that branch held the reads of the next groups until the one before came in,
// where a large map misses the caches.
// Blending, in one pass: a span blends from its column's previous sample, which the step then
// replaces (every column's sample is kept, Columns); two passes would need the previous samples
// noted as well, and the blend's arithmetic, most of a step, leaves them nothing to gain
// (docs/performance.md).
template <bool kBlend, class Reader>
[[gnu::target("avx2")]] int sweep_line_avx2(const Reader& shifted, const Projection p, double d, int k0, int k1, int s0,
                                            Columns& cols, int& open, StripWriter out) {
  const auto& r = base_reader(shifted);
  constexpr bool kBilinear = std::is_same_v<typename Reader::Sample, Bilerp>;
  constexpr bool kColor = kBlend || kBilinear;  // colours read with the codes (else at drawing)
  int* const ybuf = cols.ybuf.data();
  const int first = k0 - reader_shift(shifted);  // the reader's sample of column k0
  WidePositions x(r.line.x0, r.line.dx, first), y(r.line.y0, r.line.dy, first);
  const int groups = (k1 - k0) / 8;
  int filled = 0;  // columns filled here (a local, kept in a register)
  if constexpr (kBlend) {
    for (int k = k0; k < k0 + 8 * groups; k += 8, x.next(), y.next()) {
      const WideStep s = wide_step<kColor>(r, p, x, y, ybuf + k, filled);
      if (s.draw) {  // draw the spans
        alignas(32) int tv[8], ev[8];
        alignas(32) Pixel cv[8];
        alignas(32) double edge[8];
        _mm256_store_si256(reinterpret_cast<__m256i*>(tv), s.top);
        _mm256_store_si256(reinterpret_cast<__m256i*>(ev), s.empty);
        _mm256_store_si256(reinterpret_cast<__m256i*>(cv), s.t.color);
        _mm256_store_pd(edge, s.edge_lo);
        _mm256_store_pd(edge + 4, s.edge_hi);
        for (unsigned draw = s.draw; draw; draw &= draw - 1) {
          const int c = __builtin_ctz(draw), kc = k + c;
          blended_span(out, s0 + kc, tv[c], ev[c], cols.prev_edge[kc], cols.prev_d[kc], cols.prev_color[kc], edge[c], d,
                       cv[c]);
        }
      }
      // every column's sample is its next step's previous one
      _mm256_storeu_pd(cols.prev_edge.data() + k, s.edge_lo);
      _mm256_storeu_pd(cols.prev_edge.data() + k + 4, s.edge_hi);
      _mm256_storeu_pd(cols.prev_d.data() + k, _mm256_set1_pd(d));
      _mm256_storeu_pd(cols.prev_d.data() + k + 4, _mm256_set1_pd(d));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(cols.prev_color.data() + k), s.t.color);
    }
  } else {
    thread_local std::vector<GroupSpans> spans;  // grown to the widest run, then reused
    if (spans.size() < std::size_t(groups)) spans.resize(std::size_t(groups));
    for (int g = 0; g < groups; ++g, x.next(), y.next()) {  // read, project, raise the y-buffer
      const WideStep s = wide_step<kColor>(r, p, x, y, ybuf + k0 + 8 * g, filled);
      GroupSpans& n = spans[std::size_t(g)];
      n.draw = s.draw;
      _mm256_store_si256(reinterpret_cast<__m256i*>(n.top), s.top);
      _mm256_store_si256(reinterpret_cast<__m256i*>(n.empty), s.empty);
      _mm256_store_si256(reinterpret_cast<__m256i*>(n.color), kColor ? s.t.color : s.index);
    }
    for (int g = 0; g < groups; ++g) {  // draw the spans
      const GroupSpans& n = spans[std::size_t(g)];
      for (unsigned draw = n.draw; draw; draw &= draw - 1) {
        const int c = __builtin_ctz(draw), kc = k0 + 8 * g + c;
        out.span(s0 + kc, n.top[c], n.empty[c], kColor ? n.color[c] : r.texels[n.color[c]].color, d);
      }
    }
  }
  open -= filled;
  return k0 + 8 * groups;
}

#endif

}  // namespace voxel
