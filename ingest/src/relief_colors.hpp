#pragma once
// Colour ramps in gdaldem color-relief's colour file format, interpolated as `gdaldem
// color-relief` (GDAL 3.6, default mode: linear interpolation) does, so that
// `--color relief --hillshade none` equals its output.
//
// File: one entry per line, fields separated by spaces, tabs, commas or colons; lines whose first
// field starts with '#' or '/' and lines with fewer than 2 fields are skipped.
//   ELEVATION R G B [A]      ELEVATION colour-name [A]
// ELEVATION is metres, `N%` (the valid minimum + N/100 x (max - min) of the DEM, N in [0, 100]),
// or `nv` (the colour of nodata). R G B A are integers 0..255 (A is read and ignored: the dataset
// is RGB, as gdaldem's output without -alpha). Colour names are gdaldem's: white black red green
// blue yellow magenta cyan aqua grey gray orange brown purple violet indigo.
// Lookup of height h (entries sorted by elevation, stable): below the first entry its colour,
// above the last the last; on an entry that entry; between two, each channel is
// int(0.45 + c0 + t (c1 - c0)) with t = (h - e0) / (e1 - e0), as gdaldem.
// Unlike gdaldem, a malformed number or colour is an error naming the file and line, and N%
// uses the DEM's real valid range, never min/max statistics stored in the file.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace voxel::ingest_detail {

struct ReliefEntry {
  double value = 0;  // metres, or a fraction in [0, 1] when percent
  bool percent = false;
  std::array<int, 3> rgb{0, 0, 0};
};

struct ReliefRamp {
  std::string source;                        // the file read
  std::vector<ReliefEntry> entries;          // in file order, percentages unresolved
  std::optional<std::array<int, 3>> nodata;  // the `nv` colour
  // Resolves percentages against the valid range and sorts (stable) by elevation.
  ReliefRamp resolved(double min_m, double max_m) const;
  // Colour of height h (metres) on a resolved ramp.
  std::array<std::uint8_t, 3> color(double h) const;
};

// Names of the ramps that ship in config/relief/ (NAME.txt).
std::vector<std::string> named_relief_ramps();
// A path to an existing file, or a ramp name looked up in $VOXEL_RELIEF_DIR, then
// <executable>/../share/voxel/relief, then the source tree's config/relief. Throws
// Error("--relief-colors") naming the file and line that is wrong, or the names it knows.
ReliefRamp read_relief_ramp(const std::string& file_or_name);
ReliefRamp parse_relief_ramp(const std::string& text, const std::string& source);

}  // namespace voxel::ingest_detail
