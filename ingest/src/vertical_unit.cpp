#include "vertical_unit.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include <ogr_spatialref.h>

#include "voxel/core/error.hpp"

namespace voxel::ingest_detail {

namespace {

// The US survey foot is 1200/3937 m exactly (EPSG 9003); the international foot 0.3048 m (EPSG 9002).
constexpr double kFoot = 0.3048, kUsSurveyFoot = 1200.0 / 3937.0;

struct Spelling {
  const char* key;  // lower case, without spaces, '_', '-', '.', '(' and ')'
  const char* name;
  double to_metres;
};

// GDAL band UnitTypes seen in the wild and from drivers (GTiff reports its vertical units as
// "metre", "foot", "US survey foot"), OGR/ESRI unit names (SRS_UL_*: "Meter", "Foot_US",
// "Foot (International)"), PROJ's short names ("m", "ft", "us-ft") and the common abbreviations.
constexpr std::array kSpellings = {
    Spelling{"m", "m", 1},
    Spelling{"metre", "m", 1},
    Spelling{"meter", "m", 1},
    Spelling{"metres", "m", 1},
    Spelling{"meters", "m", 1},
    Spelling{"internationalmetre", "m", 1},
    Spelling{"internationalmeter", "m", 1},
    Spelling{"ft", "ft", kFoot},
    Spelling{"foot", "ft", kFoot},
    Spelling{"feet", "ft", kFoot},
    Spelling{"internationalfoot", "ft", kFoot},
    Spelling{"footinternational", "ft", kFoot},
    Spelling{"intlfoot", "ft", kFoot},
    Spelling{"ftintl", "ft", kFoot},
    Spelling{"ftus", "ftUS", kUsSurveyFoot},
    Spelling{"usft", "ftUS", kUsSurveyFoot},
    Spelling{"footus", "ftUS", kUsSurveyFoot},
    Spelling{"feetus", "ftUS", kUsSurveyFoot},
    Spelling{"usfoot", "ftUS", kUsSurveyFoot},
    Spelling{"usfeet", "ftUS", kUsSurveyFoot},
    Spelling{"ussurveyfoot", "ftUS", kUsSurveyFoot},
    Spelling{"ussurveyfeet", "ftUS", kUsSurveyFoot},
    Spelling{"surveyfoot", "ftUS", kUsSurveyFoot},
    Spelling{"footussurvey", "ftUS", kUsSurveyFoot},
    Spelling{"cm", "cm", 0.01},
    Spelling{"centimetre", "cm", 0.01},
    Spelling{"centimeter", "cm", 0.01},
    Spelling{"centimetres", "cm", 0.01},
    Spelling{"centimeters", "cm", 0.01},
    Spelling{"mm", "mm", 0.001},
    Spelling{"millimetre", "mm", 0.001},
    Spelling{"millimeter", "mm", 0.001},
    Spelling{"millimetres", "mm", 0.001},
    Spelling{"millimeters", "mm", 0.001},
    Spelling{"dm", "dm", 0.1},
    Spelling{"decimetre", "dm", 0.1},
    Spelling{"decimeter", "dm", 0.1},
    Spelling{"km", "km", 1000},
    Spelling{"kilometre", "km", 1000},
    Spelling{"kilometer", "km", 1000},
};

std::string key_of(const std::string& name) {
  std::string k;
  for (unsigned char c : name)
    if (!std::isspace(c) && c != '_' && c != '-' && c != '.' && c != '(' && c != ')') k += char(std::tolower(c));
  return k;
}

}  // namespace

std::optional<VerticalUnit> unit_named(const std::string& name) {
  const std::string k = key_of(name);
  if (k.empty()) return std::nullopt;
  for (const auto& s : kSpellings)
    if (k == s.key) return VerticalUnit{s.name, s.to_metres};
  return std::nullopt;
}

VerticalUnit parse_z_unit(const std::string& text) {
  if (auto u = unit_named(text)) {
    u->from = "--z-unit";
    return *u;
  }
  char* end = nullptr;
  const double f = std::strtod(text.c_str(), &end);
  if (!text.empty() && end && *end == '\0' && std::isfinite(f) && f > 0) return {text, f, "--z-unit"};
  throw Error("--z-unit", "'" + text + "' is not m, ft, ftUS or a factor (metres per source unit, > 0)");
}

VerticalUnit declared_unit(GDALRasterBandH band, OGRSpatialReferenceH srs, const std::string& dem_path) {
  const char* unit_type = band ? GDALGetRasterUnitType(band) : nullptr;
  if (unit_type && *unit_type) {
    auto u = unit_named(unit_type);
    if (!u)
      throw Error(dem_path, "declares its heights in '" + std::string(unit_type) +
                                "' (band UnitType), a unit ingest does not know; pass --z-unit m|ft|ftUS|FACTOR "
                                "(FACTOR: metres per source unit)");
    u->from = "band UnitType '" + std::string(unit_type) + "'";
    return *u;
  }
  if (srs && OSRIsCompound(srs)) {
    const auto* s = OGRSpatialReference::FromHandle(srs);
    const char* name = nullptr;
    const double to_metres = s->GetTargetLinearUnits("VERT_CS", &name);
    if (!(std::isfinite(to_metres) && to_metres > 0))
      throw Error(dem_path, "its vertical CRS has no usable axis unit; pass --z-unit m|ft|ftUS|FACTOR");
    const std::string unit = name ? name : "";
    const char* code = s->GetAuthorityCode("VERT_CS");
    const std::string vertical = code ? "EPSG:" + std::string(code) : std::string("its vertical CRS");
    // The CRS defines the factor itself; the short name is used when it is the same unit.
    VerticalUnit u{unit, to_metres, "vertical CRS " + vertical + " axis unit '" + unit + "'"};
    if (auto known = unit_named(unit); known && std::abs(known->to_metres - to_metres) <= 1e-12 * to_metres)
      u.name = known->name;
    return u;
  }
  return {"m", 1, "none declared (no band UnitType, no vertical CRS): metres assumed"};
}

}  // namespace voxel::ingest_detail
