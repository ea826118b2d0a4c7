#pragma once
// Which bands of an imagery file make the colour, and how their values become bytes
// (--bands, --stretch; docs/ingest.md, "Imagery bands and stretch").
//
// Bands: --bands R,G,B (1-based) when given; otherwise the bands whose colour interpretation is
// red, green and blue; otherwise a palette is expanded, a one- or two-band raster is grey
// (band 1 as R, G and B), and three or more bands are taken as 1, 2, 3 with a warning naming the
// interpretations found. An alpha band (interpretation alpha) masks the colour in automatic mode.
//
// Stretch: each colour band's values [low, high] map linearly to [0, 255] and are clipped
// (gdal_translate -scale low high 0 255). minmax: low, high = the band's minimum and maximum;
// pLOW-HIGH: the LOW and HIGH percentiles of its valid pixels (0 <= LOW < HIGH <= 100). Both are
// computed from every pixel of the band (a histogram: exact for 8-bit bands, 4096 buckets between
// the minimum and maximum otherwise, interpolated within the bucket); stored STATISTICS_*
// metadata are never read, since real files store wrong ones. Nodata pixels are not counted.
// Automatic: none for 8-bit RGB (bands interpreted red, green, blue, or a three-band file with
// at most an alpha band besides), palette or grey imagery; p2-98 for anything else (Landsat-like
// multispectral files, 16-bit or float imagery).
#include <array>
#include <string>
#include <vector>

#include <gdal.h>
#include <nlohmann/json.hpp>

namespace voxel::ingest_detail {

struct Stretch {
  enum class Kind { automatic, none, minmax, percent };
  Kind kind = Kind::automatic;
  double low = 2, high = 98;  // percent, percent only
  std::string text() const;   // as --stretch spells it: auto, none, minmax, p2-98
};

// Parses --stretch ("" or "auto": automatic); throws Error("--stretch", ...) naming the value.
Stretch parse_stretch(const std::string& text);

struct BandPlan {
  std::array<int, 3> colour{1, 2, 3};            // R, G, B band numbers (1-based); unused with a palette
  bool palette = false;                          // expand the colour table to RGBA
  int alpha = 0;                                 // alpha band number, 0 for none
  Stretch stretch;                               // resolved: never automatic
  std::array<std::array<double, 2>, 3> range{};  // source values mapped to 0 and 255 (stretched only)
  std::vector<std::string> interpretation;       // every band's colour interpretation, as GDAL names it
  std::string warning;                           // non-empty when the bands were guessed
};

// The plan for one open imagery file. Throws Error("--bands", ...) for a band the file lacks.
BandPlan plan_bands(GDALDatasetH ds, const std::string& path, const std::vector<int>& bands, const Stretch& stretch);

// {"bands": [R, G, B], "stretch": "p2-98", "range": [[low, high] x 3]} ("palette" for bands).
nlohmann::json to_json(const BandPlan& plan);

}  // namespace voxel::ingest_detail
