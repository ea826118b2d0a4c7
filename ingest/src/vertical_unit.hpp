#pragma once
// The unit of a DEM's heights, and the factor that makes them metres. Sources, in order of trust:
// --z-unit (the user's word), the band's UnitType (what the file says of this band), the axis
// unit of the vertical part of a compound CRS (what the file says of its datum). A DEM that
// declares neither is taken as metres, and the manifest says so. A unit string that is not known
// is refused: a silent metre would make feet terrain 3.28 times too tall.
#include <optional>
#include <string>

#include <gdal.h>
#include <ogr_srs_api.h>

namespace voxel::ingest_detail {

struct VerticalUnit {
  std::string name;       // "m", "ft", "ftUS", "cm", "mm", "dm", "km", or the --z-unit FACTOR as given
  double to_metres = 1;   // metres per source unit, finite and > 0
  std::string from = "";  // where it came from, for the manifest: "--z-unit", "band UnitType 'foot'", ...
};

// The unit a name means, with GDAL's and OGR's spellings ("metre", "foot", "US survey foot",
// "Foot_US", "ftUS", "us-ft", ...; case, spaces, '_', '-', '.' and parentheses ignored); nullopt
// when the name is unknown. An empty name is nullopt too (nothing declared).
std::optional<VerticalUnit> unit_named(const std::string& name);

// --z-unit: m|ft|ftUS (or another name unit_named knows), or FACTOR, the metres per source unit
// (a finite number > 0). Throws Error("--z-unit") otherwise.
VerticalUnit parse_z_unit(const std::string& text);

// The unit the DEM declares: band UnitType first, then the vertical CRS of a compound `srs`
// (null allowed), else metres with `from` saying none was declared. Throws Error(dem_path) naming
// the unit and --z-unit when the declared unit is not one unit_named knows.
VerticalUnit declared_unit(GDALRasterBandH band, OGRSpatialReferenceH srs, const std::string& dem_path);

}  // namespace voxel::ingest_detail
