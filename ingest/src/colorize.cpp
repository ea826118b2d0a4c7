#include "colorize.hpp"

#include "ingest_trace.hpp"
#include "parallel.hpp"
#include "round_half_away.hpp"

#include <algorithm>
#include <cmath>

namespace voxel::ingest_detail {

namespace {

// tint(), inlined into the colour pass (a call a sample otherwise).
[[gnu::always_inline]] inline std::array<std::uint8_t, 3> tint_of(double t) {
  struct Stop {
    double t;
    double c[3];
  };
  static constexpr Stop stops[] = {{0.00, {70, 120, 60}},
                                   {0.30, {150, 170, 90}},
                                   {0.60, {170, 140, 90}},
                                   {0.85, {150, 130, 120}},
                                   {1.00, {245, 245, 245}}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  int k = 0;
  while (k < 3 && t > stops[k + 1].t) ++k;
  const double u = (t - stops[k].t) / (stops[k + 1].t - stops[k].t);
  std::array<std::uint8_t, 3> out{};
  for (int i = 0; i < 3; ++i)
    out[i] = std::uint8_t(round_half_away(stops[k].c[i] + u * (stops[k + 1].c[i] - stops[k].c[i])));
  return out;
}

}  // namespace

std::array<std::uint8_t, 3> tint(double t) { return tint_of(t); }

RgbRaster colorize(const Raster<float>& z, const Raster<float>& shade, const Raster<std::uint8_t>* shadow,
                   const Imagery* imagery, Base base, double min_m, double max_m, const ReliefRamp* ramp,
                   const Raster<float>* svf) {
  RgbRaster out(z.width, z.height);
  const double range = max_m > min_m ? max_m - min_m : 1.0;
  parallel_rows(z.height, [&](int ra, int rb) {
    TraceSpan span("colour rows");
    for (int r = ra; r < rb; ++r) {
      for (int c = 0; c < z.width; ++c) {
        if (std::isnan(z.at(c, r))) continue;  // nodata: black, never shown as terrain
        double s = shade.at(c, r);
        if (shadow && shadow->at(c, r)) s *= 0.5;
        if (svf) s *= svf->at(c, r);
        std::uint8_t* px = out.px(c, r);
        if (base == Base::shade) {
          px[0] = px[1] = px[2] = round_to_byte(s);
          continue;
        }
        auto col = ramp ? ramp->color(z.at(c, r)) : tint_of((z.at(c, r) - min_m) / range);
        if (base == Base::imagery && imagery) {
          const int a = imagery->alpha.at(c, r);
          const std::uint8_t* im = imagery->rgb.px(c, r);
          for (int i = 0; i < 3; ++i) col[i] = std::uint8_t((im[i] * a + col[i] * (255 - a) + 127) / 255);
        }
        for (int i = 0; i < 3; ++i) px[i] = round_to_byte(col[i] * s / 255.0);
      }
    }
  });
  return out;
}

}  // namespace voxel::ingest_detail
