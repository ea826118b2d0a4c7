// The Voxel Space sweep, the classic loop of NovaLogic's Comanche and s-macke/VoxelSpace
// (docs/camera.md):
//
//   for d from d_near to d_far, step growing with d:         (front to back)
//       level = map level for d                              (coarser far away)
//       for each column c:                                   (one ground line across the view)
//           z, colour = sample(level, P(d))
//           top = ceil(row(z, d) - 0.5)
//           if top < ybuffer[c]:                             (each pixel written once)
//               draw rows [top, ybuffer[c]) of column c      (one vertical span)
//               ybuffer[c] = top                             (a column stops when full)
//   rows still empty are sky
//
// sweep() below is that loop over one strip's columns, sweep_line() its inner loop; what feeds it
// keeps the loop itself as it is:
// - the depth schedule is made once per render (ground_line.hpp), the ground line and the
//   projection once per depth step, so a column costs a read, a multiply-add and a compare;
// - a read is one 8-byte texel (colour and height side by side, texel.hpp) through a reader that
//   make_reader() (make_reader.hpp) picks per depth step for the level's layout (sampler.hpp): a
//   mask on periodic power-of-two maps, a clamp on other single-array levels; on tiled levels the
//   columns go in runs that stay in one tile, each read from its tile alone (the tile table only
//   where a read straddles two tiles);
// - spans go down a column-major 32-bit strip buffer (strip.hpp) in whole 16-row blocks, and the
//   strip is transposed into the image once; strips are as wide as the core's L2 allows (a depth
//   step's set-up is per strip);
// - the inner loop takes eight columns at a time where the CPU has AVX2 (sweep_avx2.hpp): gathers
//   keep eight reads in flight where a large dataset misses the caches, a bilinear read and its
//   colour blend are eight lanes' arithmetic, and the same bytes come out; without blending the
//   loop goes over a run twice, reading, projecting and raising the y-buffer first and drawing the
//   noted spans after, so that no branch on a read holds the reads after it;
// - a blended span needs the column's previous sample: each column keeps its edge, depth and
//   colour (columns.hpp), the colour made at the step that reads it (the wide loop makes eight at
//   once; made only on drawing, it would need the sample's four texels kept instead);
// - no per-column branch depends on the preset: sampling and span blending are template
//   parameters;
// - a column that enters a bounded map from outside starts its y-buffer at the row of the map's
//   base instead of the image's bottom (floor_at_the_edge, map_edge.hpp): the map's side wall,
//   its first span, stops at the base, and the loop itself is unchanged; with water shown, the
//   rows left empty that meet the sea beyond the edge are drawn as it after the loop (fill_sea);
// - steps that cannot draw are not swept: before any terrain can be on screen (render.cpp,
//   drop_hidden_steps), and where the highest code under a step's ground line (the tiles' 16 x 16
//   block maxima) projects below every empty row of the strip (line_hidden; docs/performance.md
//   has the share of steps skipped);
// - with a tolerance in pixels, next_step() takes the schedule's steps as candidates and skips
//   those over which the ground under the strip cannot change the image by more than it (the
//   blocks' height range, projected): flat or far ground takes long steps (docs/camera.md).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>

#include "columns.hpp"
#include "make_reader.hpp"
#include "map_edge.hpp"
#include "sampler.hpp"
#include "strip.hpp"
#include "sweep_avx2.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/sweep_culling.hpp"

namespace voxel {

namespace {

// One depth step over columns [k0, k1) of a strip whose first sample column is s0: the classic
// inner loop. `read(k, texel)` is the sample under column k (false: no terrain there).
// (Reader and Projection by value: copies the compiler keeps in registers, since the span writes
// cannot alias them.)
template <bool kBlend, class Reader, class Writer>
[[gnu::noinline]] void sweep_line(const Reader read, const Projection p, double d, int k0, int k1, int s0,
                                  Columns& cols, Writer out) {
  int* const ybuf = cols.ybuf.data();
  double *const prev_edge = cols.prev_edge.data(), *const prev_d = cols.prev_d.data();
  Pixel* const prev_color = cols.prev_color.data();
  int open = cols.open;
#if VOXEL_SWEEP_AVX2
  if constexpr (Wide<Reader>::value)  // eight columns at a time where the CPU can
    if (use_avx2() && wide_ok(base_reader(read))) k0 = sweep_line_avx2<kBlend>(read, p, d, k0, k1, s0, cols, open, out);
#endif
  for (int k = k0; k < k1; ++k) {
    const int empty = ybuf[k];
    if (empty == 0) continue;  // column full
    typename Reader::Sample t;
    if (!read(k, t)) {  // read
      if constexpr (kBlend) prev_edge[k] = NAN;
      continue;
    }
    const double edge = p.edge(t.code);  // project
    const int top = top_row(edge, empty);
    if constexpr (kBlend) {
      const Pixel c = color_of(t);  // (every step: the next step may blend towards it)
      if (top < empty) blended_span(out, s0 + k, top, empty, prev_edge[k], prev_d[k], prev_color[k], edge, d, c);
      prev_edge[k] = edge;
      prev_d[k] = d;
      prev_color[k] = c;
    } else if (top < empty) {
      out.span(s0 + k, top, empty, color_of(t), d);  // draw the span [top, empty)
    }
    if (top < empty) {  // raise the y-buffer
      ybuf[k] = top;
      if (top == 0) --open;
    }
  }
  cols.open = open;
}

// Whether no column of the strip can draw at this depth step: the highest code under the ground
// line (PinnedView::max_code, taken over pieces of the line no longer than a block) projects at
// or below the lowest empty row of every column. A sample draws only where its edge is at most
// lowest_empty - 1, so a half-row margin covers the loops' rounding (the AVX2 one in float).
template <bool kBilinear>
bool line_hidden(const PinnedView& terrain, int level, const GroundLine& g, int columns, const Projection& p,
                 int lowest_empty) {
  const double reach = lowest_empty - 0.5;
  const double per_column = std::max(std::abs(g.dx), std::abs(g.dy));
  const int piece = per_column > 0 ? int(std::clamp(kCodeBlock / per_column, 1.0, double(columns))) : columns;
  for (int k = 0; k < columns; k += piece) {
    const int last = std::min(columns - 1, k + piece - 1);
    const double xa = g.x0 + k * g.dx, xb = g.x0 + last * g.dx, ya = g.y0 + k * g.dy, yb = g.y0 + last * g.dy;
    // The samples the columns read (floor, and floor + 1 for bilinear), a sample of margin for
    // the fixed-point line's rounding.
    const float top =
        terrain.max_code(level, floor_to_int(std::min(xa, xb)) - 1, floor_to_int(std::max(xa, xb)) + 1 + kBilinear,
                         floor_to_int(std::min(ya, yb)) - 1, floor_to_int(std::max(ya, yb)) + 1 + kBilinear);
    if (!(p.edge(top) >= reach)) return false;  // may draw (also +inf: no bound)
  }
  return true;
}

// One strip's sweep: the ground line and the projection of a depth step, and the tests that
// stop or skip a step, for sweep() below.
template <bool kBilinear, bool kBlend, class Writer>
class StripSweep {
 public:
  StripSweep(const RenderContext& cx, int s0, int s1, Writer& out)
      : cx_(cx),
        terrain_(*cx.terrain),
        s0_(s0),
        columns_(s1 - s0),
        rows_(cx.camera->height * cx.n),
        F_(cx.view->focal * cx.n),
        yh_(cx.view->horizon * cx.n),
        // Sample column s looks along f + u r with u = (s + 0.5 - W n / 2) / F.
        u0_((s0 + 0.5 - 0.5 * cx.camera->width * cx.n) / F_),
        z0_(terrain_.z_of(0)),
        zs_(terrain_.z_of(1) - z0_),
        out_(out),
        cols_(columns_, rows_, kBlend),
        floor_(columns_, rows_),
        sea_beyond_(!terrain_.periodic() && terrain_.texel_map().has_sea),
        tolerance_(cx.quality->tolerance.value_or(0)) {
    if (!terrain_.periodic()) floor_at_the_edge();
    if (cx.pace) {
      pace_.emplace(*cx.pace, cx.pace->next_allowance_ms(), cx.pace->start_step());
      tolerance_ = pace_->tolerance();
    }
  }

  // A budgeted render (cx.pace): the tolerance for the steps after step i, from the clock.
  void pace(std::size_t i) {
    if (pace_) tolerance_ = pace_->at(i, cx_.depths.size());
  }

  // The step choice: the index of the step after step i of the render's schedule (cx.depths).
  // Without a tolerance the next one, the classic loop. With one, a step j = i + 1, i + 2, i + 4,
  // ... (each candidate doubles the jump, so the check's work grows with the log of the skip, not
  // with the skip) as long as what the ground between d_i and d_j can do to the image is within
  // the tolerance: per piece of the strip's columns (no wider than a block), the height range of
  // the blocks under them there (exaggeration included) plus the ground's drop by curvature over
  // [d_i, d_j], projected at d_i (F range / d_i, in pixels); a piece whose highest code projects,
  // anywhere in [d_i, d_j], at or below its columns' lowest empty row cannot draw (as line_hidden)
  // and counts 0. A block not known (tile not pinned, off the 16-sample grid) has an infinite
  // range: no step over it is skipped.
  std::size_t next_step(std::size_t i) {
    skip_draws_ = false;
    if (!cx_.quality->tolerance || i + 2 >= cx_.depths.size()) return i + 1;
    if (wait_ > 0) {  // a check that skipped nothing waits before the next (backoff_)
      --wait_;
      return i + 1;
    }
    return check_skip(i);
  }

  // next_step()'s check, out of line: the steps that take no check stay a few instructions.
  [[gnu::noinline]] std::size_t check_skip(std::size_t i) {
    const std::vector<DepthStep>& ds = cx_.depths;
    const DepthStep& from = ds[i];
    // (read at each check: a budget's pace changes it during a frame)
    const double limit = tolerance_ * from.d / cx_.view->focal;  // cells of height: F range / d = tolerance
    const GroundLine first = line_at(from);
    const double per_column = std::max(std::abs(first.dx), std::abs(first.dy));
    const int piece = per_column > 0 ? int(std::clamp(kCodeBlock / per_column, 1.0, double(columns_))) : columns_;
    const int pieces = (columns_ + piece - 1) / piece;
    lo_.assign(pieces, INFINITY);
    hi_.assign(pieces, -INFINITY);
    slope_.assign(pieces, 0);
    reach_.resize(pieces);
    for (int p = 0; p < pieces; ++p) {  // a sample draws where its edge is at most the lowest empty row - 1
      const auto b = cols_.ybuf.begin() + p * piece;
      reach_[p] = *std::max_element(b, b + std::min(piece, columns_ - p * piece)) - 0.5;
    }
    // The samples the columns read (floor, and floor + 1 for bilinear), a sample of margin, and
    // the samples of from.level under a coarser one's (level_for_step: up to kStepLevels coarser).
    const int margin = 1 << PinnedView::kStepLevels, bilinear = kBilinear << PinnedView::kStepLevels;
    const Projection at_from = projection_at(from.d);
    GroundLine near = first;
    std::size_t j = i + 1;
    bool draws = false;
    for (std::size_t jump = 1;; jump *= 2) {
      const std::size_t next = std::min(i + jump, ds.size() - 1);
      const double d = ds[next].d;
      if (jump > 1 && d > kMaxReach * from.d) break;
      const GroundLine far = line_at({d, from.level, 0});  // in step i's level, which it reads
      const Projection at_next = projection_at(d);
      float widest = 0;
      for (int p = 0; p < pieces; ++p) {  // each piece's columns between the two lines
        const int k = p * piece, last = std::min(columns_ - 1, k + piece - 1);
        const double xs[4] = {near.x0 + k * near.dx, near.x0 + last * near.dx, far.x0 + k * far.dx,
                              far.x0 + last * far.dx};
        const double ys[4] = {near.y0 + k * near.dy, near.y0 + last * near.dy, far.y0 + k * far.dy,
                              far.y0 + last * far.dy};
        const auto [x0, x1] = std::minmax_element(xs, xs + 4);
        const auto [y0, y1] = std::minmax_element(ys, ys + 4);
        const PinnedView::CodeRange r =
            terrain_.code_range(from.level, floor_to_int(*x0) - margin, floor_to_int(*x1) + margin + bilinear,
                                floor_to_int(*y0) - margin, floor_to_int(*y1) + margin + bilinear);
        lo_[p] = std::min(lo_[p], r.lo);
        hi_[p] = std::max(hi_[p], r.hi);
        slope_[p] = std::max(slope_[p], r.slope);
        if (!hidden_between(hi_[p], reach_[p], from.d, d, at_from, at_next)) {
          // A column's ray crosses at most t = |dx| + |dy| samples from d_i to d_j, and a skipped
          // sample changes the image only where it rises above both samples drawn either side of
          // it (else the nearer one's span or the further one's covers its rows): it lies within
          // t / 2 of one of them, so it leaves that one's code by at most slope (t / 2 + margin).
          const double travel = std::max(std::abs(far.x0 + k * far.dx - first.x0 - k * first.dx) +
                                             std::abs(far.y0 + k * far.dy - first.y0 - k * first.dy),
                                         std::abs(far.x0 + last * far.dx - first.x0 - last * first.dx) +
                                             std::abs(far.y0 + last * far.dy - first.y0 - last * first.dy));
          const float along = float(slope_[p] * (0.5 * travel + kSlopeMargin));
          widest = std::max(widest, std::min(hi_[p] - lo_[p], along));
          draws = true;
          if (!(std::abs(zs_) * widest <= limit)) break;  // this candidate fails: the rest need no check
        }
      }
      const double drop = cx_.curvature * (d * d - from.d * from.d);
      if (!(std::abs(zs_) * widest + drop <= limit)) break;  // (also NaN: unknown blocks)
      j = next;
      skip_draws_ = draws;
      near = far;
      if (next + 1 >= ds.size() || jump >= kMaxSkip) break;
    }
    if (j == i + 1) {
      wait_ = backoff_;
      backoff_ = std::min(2 * backoff_, kMaxBackoff);
    } else {
      backoff_ = 1;
    }
    return j;
  }

  // Step i of the schedule, followed by step `next`: where it is projected follows the step taken,
  // and a skip that may draw reads the level of its length (level_for_step). A skip over ground
  // that cannot draw keeps the level: the colour a blended span starts from is the preset's.
  DepthStep step_to(std::size_t i, std::size_t next) const {
    const DepthStep& s = cx_.depths[i];
    if (next == i + 1 || next >= cx_.depths.size()) return s;
    const double length = cx_.depths[next].d - s.d;
    const int level = skip_draws_ ? terrain_.level_for_step(s.level, s.d, length) : s.level;
    return {s.d, level, s.d + cx_.quality->span_shift * length};
  }

  bool every_column_full() const { return cols_.open == 0; }

  // The columns that drew terrain (or the sea beyond the edge, fill_sky): a y-buffer only falls
  // by drawing, from the image's bottom or from the map's base where the column enters the map
  // from outside (floor_at_the_edge), so a column drew where it is above its floor.
  std::uint64_t terrain_columns() const {
    std::uint64_t n = 0;
    for (int k = 0; k < columns_; ++k) n += cols_.ybuf[k] < floor_[k] || (sea_beyond_ && sea_rows_[k] > 0);
    return n;
  }

  // Culling is sound where a higher code is a higher point.
  bool may_cull() const { return zs_ > 0 && sweep_culling(); }

  // The ground line of a depth step across the strip's columns.
  GroundLine line_at(const DepthStep& s) const {
    return ground_line(*cx_.view, cx_.cam_x, cx_.cam_y, s.d, u0_, F_, terrain_.grid(s.level).inv_cell,
                       kBilinear ? 0.5 : 0.0);
  }
  // Curvature: the ground drops by kappa s^2 at horizontal distance s; here s = d (the centre
  // column's), i.e. the camera rises by kappa d^2 (docs/camera.md states the error off-centre).
  Projection projection_at(double d) const {
    return Projection(yh_, F_, cx_.camera->z + cx_.curvature * d * d, z0_, zs_, d);
  }

  // Whether no empty row can be reached at depth d or beyond: terrain below the camera rises
  // towards the horizon with depth, so the highest point projects no higher than the horizon bound.
  bool out_of_reach(double d) const {
    const Projection highest(yh_, F_, cx_.camera->z, std::max(terrain_.z_max(), cx_.camera->z), 0, d);
    return top_row(highest.a, rows_) >= lowest_empty(cols_);
  }

  // Whether no column of the strip can draw at this depth step (line_hidden).
  bool hidden(const DepthStep& s, const GroundLine& line, const Projection& row) const {
    return line_hidden<kBilinear>(terrain_, s.level, line, columns_, row, lowest_empty(cols_));
  }

  // The inner loop over every column at one depth step, through the readers make_reader() picks.
  void draw(const DepthStep& s, const GroundLine& line, const Projection& row) {
    make_reader<kBilinear>(terrain_, s.level, line, columns_, [&](const auto& read, int k0, int k1) {
      sweep_line<kBlend>(read, row, s.d, k0, k1, s0_, cols_, out_);
    });
  }

  // The rows above every column's y-buffer are sky: those above all of them once for the strip,
  // the rest column by column. With water on a bounded map, the sea beyond the edge first.
  void fill_sky() {
    std::vector<int> sky_end = cols_.ybuf;  // rows [0, sky_end[k]) of column k are sky
    if (sea_beyond_) fill_sea(sky_end);
    const int shared = out_.sky_above(*std::min_element(sky_end.begin(), sky_end.end()));
    for (int k = 0; k < columns_; ++k) {
      out_.sky_rows(s0_ + k, shared, sky_end[k]);
      if (!sea_beyond_) out_.sky_rows(s0_ + k, floor_[k], rows_);  // below the map's base (floor_at_the_edge)
    }
  }

 private:
  // Whether a code projects at or below `reach` at every depth of [d0, d1] (a, b: the projections
  // at d0 and d1). Its edge is a + F (z_cam - z) / d + F kappa d over d: monotonic without
  // curvature, and with it lowest at sqrt((z_cam - z) / kappa) when that is inside.
  bool hidden_between(float code, double reach, double d0, double d1, const Projection& a, const Projection& b) const {
    if (!(zs_ > 0) || !(a.edge(code) >= reach) || !(b.edge(code) >= reach)) return false;
    const double below = cx_.camera->z - (z0_ + zs_ * double(code));  // cells under the camera
    if (cx_.curvature > 0 && below > 0) {
      const double d = std::sqrt(below / cx_.curvature);
      if (d > d0 && d < d1 && !(projection_at(d).edge(code) >= reach)) return false;
    }
    return true;
  }

  // Seen from outside, a bounded map ends at its base (map_edge.hpp): a column that enters the
  // map at depth d_in > d_near starts with its y-buffer at the first row whose ray is below the
  // base there, so its first sample's span, the map's side wall, stops at the base, and the rows
  // below it stay sky. Columns from a camera over the map keep the whole column.
  void floor_at_the_edge() {
    const Camera& cam = *cx_.camera;
    const View& v = *cx_.view;
    const double near = std::min(cam.near, cam.distance);
    const double w = terrain_.info().width, h = terrain_.info().height;
    for (int k = 0; k < columns_; ++k) {
      const double u = (s0_ + k + 0.5 - 0.5 * cam.width * cx_.n) / F_;  // as u0_ has it
      const DepthRange over =
          over_map(cx_.cam_x, cx_.cam_y, v.fx + u * v.rx, v.fy + u * v.ry, w, h, near, cam.distance);
      if (!over.enters_from_outside(near)) continue;
      const double d = over.lo;
      const Projection base(yh_, F_, cam.z + cx_.curvature * d * d, terrain_.z_base(), 0, d);
      floor_[k] = cols_.ybuf[k] = top_row(base.a, rows_);
      if (floor_[k] == 0) --cols_.open;
    }
  }

  // The sea that goes on beyond a bounded map's edge (sea_beyond_edge, map_edge.hpp) in the rows
  // no sample drew: up from the y-buffer while rows meet it (the rows that do are contiguous
  // there), and every row below the base's (floor_at_the_edge), each in the full water colour (its
  // depth unknown) at the depth it meets the sea; rows that do not meet it within the draw
  // distance stay sky. sky_end[k] becomes the top of column k's sea above its y-buffer.
  void fill_sea(std::vector<int>& sky_end) {
    const Camera& cam = *cx_.camera;
    const View& v = *cx_.view;
    const double near = std::min(cam.near, cam.distance);
    const double w = terrain_.info().width, h = terrain_.info().height, z_sea = terrain_.z_base();
    const Rgb water = terrain_.texel_map().water;
    sea_rows_.assign(columns_, 0);
    for (int k = 0; k < columns_; ++k) {
      const double u = (s0_ + k + 0.5 - 0.5 * cam.width * cx_.n) / F_;  // as u0_ has it
      const DepthRange over =
          over_map(cx_.cam_x, cx_.cam_y, v.fx + u * v.rx, v.fy + u * v.ry, w, h, near, cam.distance);
      auto sea = [&](int r) {
        return sea_beyond_edge(cam.z, (yh_ - (r + 0.5)) / F_, cx_.curvature, z_sea, near, cam.distance, over);
      };
      for (int r = cols_.ybuf[k] - 1; r >= 0; --r) {
        const double d = sea(r);
        if (std::isnan(d)) break;
        out_.put(s0_ + k, r, water, d);
        sky_end[k] = r;
        ++sea_rows_[k];
      }
      for (int r = floor_[k]; r < rows_; ++r) {
        const double d = sea(r);
        if (std::isnan(d)) {
          out_.sky(s0_ + k, r);
        } else {
          out_.put(s0_ + k, r, water, d);
          ++sea_rows_[k];
        }
      }
    }
  }

  const RenderContext& cx_;
  const PinnedView& terrain_;
  const int s0_, columns_, rows_;
  const double F_;        // focal length in sample units
  const double yh_;       // horizon row in sample rows
  const double u0_;       // u of the strip's first sample column
  const double z0_, zs_;  // z of code 0, and of one code more
  Writer& out_;
  Columns cols_;               // the y-buffer (and, blending, each column's previous sample)
  std::vector<int> floor_;     // rows [floor_[k], rows_) of column k are below the map's base: sky
  const bool sea_beyond_;      // water shown on a bounded map: the sea goes on beyond its edge
  std::vector<int> sea_rows_;  // per column: rows that show the sea beyond the edge (fill_sea)
  // next_step(): the tolerance in pixels, and each piece's lowest and highest code so far.
  // A step skips at most kMaxSkip of the schedule's steps (a bound on the area one check covers).
  static constexpr std::size_t kMaxSkip = 1024;
  // Nor beyond kMaxReach d_i: the ground one check reads grows with the square of the skip.
  static constexpr double kMaxReach = 1.5;
  double tolerance_;                    // fixed, or paced (pace_)
  std::optional<StripPace> pace_;       // a budgeted render's controller of this strip
  std::vector<float> lo_, hi_, slope_;  // slope_: the largest neighbour difference (code_slope)
  // Samples of margin on the slope bound: nearest reads cross up to two more sample edges than the
  // ray (a bilinear read is as smooth as the ray: none), and a coarser level's sample
  // (level_for_step) averages the samples up to 2 away.
  static constexpr double kSlopeMargin = (kBilinear ? 0 : 2) + (1 << PinnedView::kStepLevels);
  std::vector<double> reach_;  // per piece: the rows at or below which its samples cannot draw
  bool skip_draws_ = false;    // the last next_step() skipped ground that may draw (step_to)
  // Rough ground fails check after check: after a check that skips nothing the next waits
  // backoff_ steps, doubling up to kMaxBackoff while they fail, so that the checks cost a small
  // share of the steps they cannot skip.
  static constexpr int kMaxBackoff = 8;
  int wait_ = 0, backoff_ = 1;
};

// The classic loop (the head of this file) over sample columns [s0, s1).
template <bool kBilinear, bool kBlend, class Writer>
StripSteps sweep(const RenderContext& cx, int s0, int s1, Writer& out) {
  StripSweep<kBilinear, kBlend, Writer> strip(cx, s0, s1, out);
  std::uint64_t steps = 0, culled = 0;
  const bool cull = strip.may_cull();
  std::optional<DepthStep> held;  // the last step skipped
  const std::size_t count = cx.depths.size();
  for (std::size_t i = 0, next = 1; i < count; i = next) {  // for d from d_near to d_far (and its level)
    if (strip.every_column_full()) break;
    ++steps;
    if ((steps & 15) == 0 && strip.out_of_reach(cx.depths[i].d)) break;
    if ((steps & 15) == 0) strip.pace(i);  // a budget: the tolerance from the clock
    next = strip.next_step(i);             // the next depth: the schedule's, or further with a tolerance
    const DepthStep step = strip.step_to(i, next);
    const GroundLine line = strip.line_at(step);
    const Projection row = strip.projection_at(step.d_project);
    if (cull && strip.hidden(step, line, row)) {  // a step that cannot draw is skipped
      ++culled;
      held = step;
      continue;
    }
    // A blended span starts from its column's previous sample: the last step skipped leaves it
    // (run now, it draws nothing, as its skip showed; what the ones before it left, it overwrites,
    // but in columns that have left a bounded map, which draw nothing again).
    if (kBlend && held) {
      strip.draw(*held, strip.line_at(*held), strip.projection_at(held->d_project));
      --culled;
    }
    held.reset();
    strip.draw(step, line, row);  // for each column: sample, project, draw the span, raise the y-buffer
  }
  strip.fill_sky();  // rows still empty are sky
  return {steps, culled, strip.terrain_columns()};
}

template <class Writer>
StripSteps dispatch(const RenderContext& cx, int s0, int s1, Writer& out) {
  const bool bilinear = cx.quality->sampling == Sampling::bilinear;
  const bool blend = cx.quality->span_interpolation;
  if (bilinear) return blend ? sweep<true, true>(cx, s0, s1, out) : sweep<true, false>(cx, s0, s1, out);
  return blend ? sweep<false, true>(cx, s0, s1, out) : sweep<false, false>(cx, s0, s1, out);
}

std::atomic<bool> g_sweep_simd{true};
std::atomic<bool> g_sweep_culling{true};

}  // namespace

void set_sweep_culling(bool allowed) { g_sweep_culling.store(allowed); }
bool sweep_culling() { return g_sweep_culling.load(std::memory_order_relaxed); }

void set_sweep_simd(bool allowed) { g_sweep_simd.store(allowed); }
bool sweep_simd() { return g_sweep_simd.load(std::memory_order_relaxed); }

std::vector<DepthStep> depth_schedule(const Quality& q, const PinnedView& terrain, double near, double far) {
  std::vector<DepthStep> steps;
  double increment = q.step_min;
  for (double d = near; d <= far;) {
    increment += q.step_increment;
    const double step = std::max(increment, q.step_growth * d);  // to the next depth
    steps.push_back({d, terrain.level_for_depth(d), d + q.span_shift * step});
    d += step;
    if (steps.size() > (std::size_t(1) << 24))
      throw Error("quality.step_growth",
                  "the depth steps (step_min, step_growth) take more than 2^24 steps to the draw distance");
  }
  return steps;
}

void drop_hidden_steps(std::vector<DepthStep>& steps, double hidden) {
  std::size_t k = 0;  // steps[k + 1] hidden too: steps[k] is neither drawn nor blended from
  while (k + 1 < steps.size() && steps[k + 1].d_project <= hidden) ++k;
  steps.erase(steps.begin(), steps.begin() + std::ptrdiff_t(k));
}

StripSteps sweep_strip(const RenderContext& cx, int s0, int s1, StripWriter& out) { return dispatch(cx, s0, s1, out); }

// The ground under the camera as the sweep reads it at d_near: the level of that depth, nearest
// or bilinear (the sample grid offset half a sample, as line_at), from the pinned texels (the
// view pins the camera's own cell: PinnedView::want_level).
bool sweep_camera_below(const RenderContext& cx) {
  const PinnedView& t = *cx.terrain;
  const TerrainInfo& info = t.info();
  if (!info.periodic && !(cx.cam_x >= 0 && cx.cam_y >= 0 && cx.cam_x < info.width && cx.cam_y < info.height))
    return false;
  const int level = t.level_for_depth(std::min(cx.camera->near, cx.camera->distance));
  const double inv = t.grid(level).inv_cell;
  double code;
  if (cx.quality->sampling == Sampling::bilinear) {
    const double u = cx.cam_x * inv - 0.5, v = cx.cam_y * inv - 0.5;
    const std::int64_t i = floor_to_int(u), j = floor_to_int(v);
    const double ax = u - double(i), ay = v - double(j);
    const Texel* q[4] = {t.texel_clamped(level, i, j), t.texel_clamped(level, i + 1, j),
                         t.texel_clamped(level, i, j + 1), t.texel_clamped(level, i + 1, j + 1)};
    for (const Texel* p : q)
      if (!p || p->code <= kNoTerrainCode) return false;
    code =
        (1 - ay) * (q[0]->code + (q[1]->code - q[0]->code) * ax) + ay * (q[2]->code + (q[3]->code - q[2]->code) * ax);
  } else {
    const Texel* p = t.texel_at(level, floor_to_int(cx.cam_x * inv), floor_to_int(cx.cam_y * inv));
    if (!p || p->code <= kNoTerrainCode) return false;
    code = p->code;
  }
  return cx.camera->z < t.z_of(0) + code * (t.z_of(1) - t.z_of(0));
}

}  // namespace voxel
