#include "imagery_bands.hpp"

#include <algorithm>
#include <cmath>
#include <regex>

#include "gdal_util.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"

namespace voxel::ingest_detail {

namespace {

// Histogram of the band's valid pixels over [lo, hi] in n buckets, computed from every pixel.
std::vector<GUIntBig> histogram(GDALRasterBandH b, double lo, double hi, int n, const std::string& path) {
  std::vector<GUIntBig> h(std::size_t(n), 0);
  CPLErrorReset();
  if (GDALGetRasterHistogramEx(b, lo, hi, n, h.data(), FALSE, FALSE, nullptr, nullptr) != CE_None)
    throw Error(path, "cannot compute the band statistics for --stretch" + last_gdal_error());
  return h;
}

// The value below which `p` percent of the histogram's pixels lie, interpolated in its bucket.
double percentile(const std::vector<GUIntBig>& h, double lo, double width, double p) {
  GUIntBig total = 0;
  for (auto c : h) total += c;
  const double target = p / 100.0 * double(total);
  double below = 0;
  for (std::size_t k = 0; k < h.size(); ++k) {
    if (h[k] > 0 && below + double(h[k]) >= target)
      return lo + width * (double(k) + std::clamp((target - below) / double(h[k]), 0.0, 1.0));
    below += double(h[k]);
  }
  return lo + width * double(h.size());
}

// [low, high] of one band for `s` (minmax or percent).
std::array<double, 2> band_range(GDALRasterBandH b, const Stretch& s, const std::string& path) {
  std::array<double, 2> r{};
  if (GDALGetRasterDataType(b) == GDT_Byte) {
    // Exact: one bucket per value, [v - 0.5, v + 0.5).
    const auto h = histogram(b, -0.5, 255.5, 256, path);
    if (s.kind == Stretch::Kind::minmax) {
      int first = 0, last = 255;
      while (first < 255 && h[first] == 0) ++first;
      while (last > 0 && h[last] == 0) --last;
      r = {double(first), double(last)};
    } else {
      r = {percentile(h, -0.5, 1, s.low), percentile(h, -0.5, 1, s.high)};
    }
  } else {
    double mm[2];
    CPLErrorReset();
    if (GDALComputeRasterMinMax(b, FALSE, mm) != CE_None)
      throw Error(path, "cannot compute the band minimum and maximum for --stretch" + last_gdal_error());
    if (s.kind == Stretch::Kind::minmax || !(mm[1] > mm[0])) {
      r = {mm[0], mm[1]};
    } else {
      constexpr int n = 4096;
      const double width = (mm[1] - mm[0]) / n;
      // Bucket edges half a bucket out, so the minimum and maximum fall inside the first and last.
      const auto h = histogram(b, mm[0] - width / 2, mm[1] + width / 2, n + 1, path);
      r = {percentile(h, mm[0] - width / 2, width, s.low), percentile(h, mm[0] - width / 2, width, s.high)};
    }
  }
  if (!(r[1] > r[0])) r[1] = r[0] + 1;  // a constant band: avoid a zero-width scale
  return r;
}

}  // namespace

std::string Stretch::text() const {
  switch (kind) {
    case Kind::automatic:
      return "auto";
    case Kind::none:
      return "none";
    case Kind::minmax:
      return "minmax";
    case Kind::percent:
      return "p" + number_text(low) + "-" + number_text(high);
  }
  return "?";
}

Stretch parse_stretch(const std::string& text) {
  Stretch s;
  if (text.empty() || text == "auto") return s;
  if (text == "none" || text == "minmax") {
    s.kind = text == "none" ? Stretch::Kind::none : Stretch::Kind::minmax;
    return s;
  }
  static const std::regex percent(R"(p([0-9]+(\.[0-9]+)?)-([0-9]+(\.[0-9]+)?))");
  std::smatch m;
  if (!std::regex_match(text, m, percent))
    throw Error("--stretch", "'" + text + "' is not none, minmax or pLOW-HIGH (percentiles, e.g. p2-98)");
  s.kind = Stretch::Kind::percent;
  s.low = std::stod(m[1].str());
  s.high = std::stod(m[3].str());
  if (!(s.low < s.high && s.high <= 100))
    throw Error("--stretch", "'" + text + "' needs 0 <= LOW < HIGH <= 100 percent (e.g. p2-98)");
  return s;
}

BandPlan plan_bands(GDALDatasetH ds, const std::string& path, const std::vector<int>& bands, const Stretch& stretch) {
  BandPlan plan;
  const int count = GDALGetRasterCount(ds);
  int red = 0, green = 0, blue = 0;
  for (int k = 1; k <= count; ++k) {
    const GDALColorInterp ci = GDALGetRasterColorInterpretation(GDALGetRasterBand(ds, k));
    plan.interpretation.push_back(GDALGetColorInterpretationName(ci));
    if (ci == GCI_RedBand && !red) red = k;
    if (ci == GCI_GreenBand && !green) green = k;
    if (ci == GCI_BlueBand && !blue) blue = k;
    if (ci == GCI_AlphaBand && !plan.alpha) plan.alpha = k;
  }
  const bool rgb = red && green && blue;
  // Three bands (and maybe an alpha) are RGB by their count, whatever their interpretation says.
  const bool three = count == 3 || (count == 4 && plan.alpha == 4);
  bool grey = false;
  if (!bands.empty()) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (bands[i] > count)
        throw Error("--bands",
                    "band " + std::to_string(bands[i]) + " asked for, but " + path + " has " + std::to_string(count));
      plan.colour[i] = bands[i];
    }
    plan.alpha = 0;  // the colour is what was asked for, unmasked
  } else if (count > 0 && GDALGetRasterColorTable(GDALGetRasterBand(ds, 1)) != nullptr) {
    plan.palette = true;
    plan.alpha = 0;
  } else if (rgb) {
    plan.colour = {red, green, blue};
  } else if (count >= 3) {
    plan.colour = {1, 2, 3};
    std::string found;
    for (const auto& name : plan.interpretation) found += (found.empty() ? "" : ", ") + name;
    plan.warning = path + ": no bands are interpreted as red, green and blue (found " + found +
                   "); using bands 1,2,3 (choose them with --bands, e.g. 3,2,1 for Landsat natural colour)";
  } else {
    plan.colour = {1, 1, 1};
    grey = true;
  }
  if (plan.alpha == plan.colour[0] || plan.alpha == plan.colour[1] || plan.alpha == plan.colour[2]) plan.alpha = 0;

  plan.stretch = stretch;
  if (plan.palette) {
    plan.stretch.kind = Stretch::Kind::none;  // a palette's entries are colours already
  } else if (stretch.kind == Stretch::Kind::automatic) {
    bool bytes = true;
    for (int b : plan.colour) bytes = bytes && GDALGetRasterDataType(GDALGetRasterBand(ds, b)) == GDT_Byte;
    plan.stretch.kind = bytes && (rgb || three || grey) ? Stretch::Kind::none : Stretch::Kind::percent;
    plan.stretch.low = 2;
    plan.stretch.high = 98;
  }
  if (plan.stretch.kind != Stretch::Kind::none)
    for (int i = 0; i < 3; ++i) {
      const int b = plan.colour[std::size_t(i)];
      const int first = int(std::find(plan.colour.begin(), plan.colour.end(), b) - plan.colour.begin());
      plan.range[std::size_t(i)] =
          first < i ? plan.range[std::size_t(first)] : band_range(GDALGetRasterBand(ds, b), plan.stretch, path);
    }
  return plan;
}

nlohmann::json to_json(const BandPlan& plan) {
  nlohmann::json j;
  j["bands"] = plan.palette ? nlohmann::json("palette") : nlohmann::json(plan.colour);
  if (plan.alpha) j["alpha_band"] = plan.alpha;
  j["stretch"] = plan.stretch.text();
  if (plan.stretch.kind != Stretch::Kind::none) j["stretch_range"] = plan.range;
  j["interpretation"] = plan.interpretation;
  return j;
}

}  // namespace voxel::ingest_detail
