#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/metadata.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/look_at.hpp"
#include "voxel/core/rgb_hex.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"
#include "voxel/render/params.hpp"
#include "voxel/render/pose.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/suggested_camera.hpp"

namespace voxel {
namespace {

// A number flag checked against the parameter table's domain, as the other front ends check it.
CLI::Validator table_domain(const char* name, const char* metavar) {
  return CLI::Validator(
      [name](std::string& text) -> std::string {
        std::string error;
        const auto v = number_from_text(text, error);
        if (!v) return "\"" + text + "\" " + error;
        return domain_error(render_param(name), *v).value_or("");
      },
      metavar, name);
}

}  // namespace

void ViewFlags::add_to(CLI::App& cmd) {
  cmd.add_option("--map", map, "classic map pair COLOR.png:HEIGHT.png");
  cmd.add_option("--dataset", dataset, "dataset folder (manifest.json + tiles)");
  cmd.add_option("--camera", camera_file,
                 "JSON camera file (keys as the flags), a pose file (--pose-out) or a still this program wrote "
                 "(FILE.png/.jpg/.webp: its pose); flags override it");
  cmd.add_option("--x", x, "camera x in cells");
  cmd.add_option("--y", y, "camera y in cells");
  cmd.add_option("--alt", alt, "camera altitude in metres (map pairs: cells)");
  cmd.add_option("--heading", heading, "degrees clockwise from north (-y)");
  // Domains and defaults are the renderer's (Camera{}, validate()'s limits).
  const Camera d;
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  cmd.add_option("--pitch", pitch,
                 "degrees, positive looks up, in (-" + num(kMaxPitchDeg) + ", " + num(kMaxPitchDeg) + ") (default " +
                     num(d.pitch_deg) + ")");
  cmd.add_option("--fov", fov,
                 "horizontal field of view in degrees, in [" + num(kMinFovDeg) + ", " + num(kMaxFovDeg) +
                     "] (default " + num(d.fov_deg) + ")");
  cmd.add_option("--width", width, "output width in pixels (default " + num(d.width) + ")");
  cmd.add_option("--height", height, "output height in pixels (default " + num(d.height) + ")");
  cmd.add_option("--distance", distance, "draw distance in cells (default " + num(d.distance) + ")");
  cmd.add_option("--quality", quality, "fast|balanced|high|reference (default balanced; --camera STILL: its own)");
  cmd.add_option("--sky", sky, "flat sky colour RRGGBB (default: a gradient)");
  cmd.add_option("--fog", fog, "fog distance in cells (default: no fog)");
  cmd.add_option("--exaggeration", exaggeration, "vertical exaggeration (default 1)");
  cmd.add_option("--sea-level,--sea_level", sea_level, "water surface in metres: terrain below it renders as water");
  cmd.add_option("--water", water, "water colour RRGGBB (default 1E5082)");
  cmd.add_option("--curvature", curvature, "Earth curvature on|off (default on for georeferenced datasets)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--refraction", refraction, "refraction coefficient K in [-1, 1) (default 0.13)");
  cmd.add_option("--tolerance", tolerance,
                 "largest screen-space error from skipped terrain, pixels, in (0, 1e6] (default: every step)")
      ->check(table_domain("tolerance", "PX"));
  cmd.add_option("--budget-ms", budget_ms,
                 "render time to aim at, ms, in (0, 60000]: the tolerance is chosen from a cost model (not with "
                 "--tolerance)")
      ->check(table_domain("budget_ms", "N"));
  cmd.add_option("--threads", threads, "threads for the render and the JPEG encoding (0: every core)");
  cmd.add_option("--lat", lat, "camera latitude, WGS 84 degrees (instead of --x/--y; needs a georeferenced dataset)");
  cmd.add_option("--lon", lon, "camera longitude, WGS 84 degrees");
  cmd.add_option("--alt-ref,--alt_ref", alt_ref, "msl: --alt above the datum; agl: above the ground under the camera")
      ->check(CLI::IsMember({"msl", "agl"}));
  cmd.add_option(
      "--look-at,--look_at", look_at,
      "X,Y[,Z]: look at this point (cells; Z metres, default the ground there) instead of --heading/--pitch");
  cmd.add_option("--look-at-lat,--look_at_lat", look_at_lat, "look at this latitude (degrees)");
  cmd.add_option("--look-at-lon,--look_at_lon", look_at_lon, "look at this longitude (degrees)");
  cmd.add_option("--look-at-alt,--look_at_alt", look_at_alt,
                 "altitude of the look-at point, metres (default: the ground there)");
}

std::optional<GeoRef> ViewFlags::georef() const {
  if (dataset.empty()) return std::nullopt;
  return GeoRef::from_manifest(read_manifest(dataset));
}

std::shared_ptr<Terrain> ViewFlags::open_terrain() const {
  if (map.empty() == dataset.empty())
    throw Error("--map", "give exactly one of --map COLOR.png:HEIGHT.png or --dataset DIR");
  if (!map.empty()) {
    auto [color, height] = split_map_argument(map);
    return open_map_pair(color, height, [](const std::string& m) { std::cerr << "voxel: notice: " << m << "\n"; });
  }
  return open_dataset(dataset, std::make_shared<TileCache>(std::uint64_t(1) << 30));
}

namespace {

// "RRGGBB" or "#RRGGBB" -> colour; throws Error(flag).
Rgb hex_colour(const std::string& text, const std::string& flag) {
  if (auto c = parse_rgb_hex(text)) return *c;
  throw Error(flag, "'" + text + "' is not a colour RRGGBB (six hex digits)");
}

// A camera file, a pose file or a still's pose (by the extension: .png, .jpg, .jpeg, .webp).
nlohmann::json read_camera_source(const std::string& path) {
  std::string text;
  if (codec::format_from_path(path)) {
    auto pose = codec::read_pose_text_file(path);
    if (!pose)
      throw Error(path, std::string("the image has no pose (no ") + codec::kPoseKey +
                            " metadata): only stills written by voxel render or GET /v1/render carry one");
    text = *pose;
  } else {
    std::ifstream f(path);
    if (!f) throw Error(path, "cannot open the camera file");
    std::stringstream s;
    s << f.rdbuf();
    text = s.str();
  }
  auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw Error(path, "camera file is not a JSON object");
  if (codec::format_from_path(path) && !is_pose(j)) throw Error(path, "the image's pose has no camera object");
  return j;
}

// The camera keys of a camera file, or of a pose (its camera, with the scene's exaggeration, which
// converts metres to cells).
nlohmann::json read_camera_file(const std::string& path) {
  nlohmann::json j = read_camera_source(path);
  if (!is_pose(j)) return j;
  nlohmann::json c = j["camera"];
  if (j.contains("scene") && j["scene"].is_object() && j["scene"].contains("exaggeration"))
    c["exaggeration"] = j["scene"]["exaggeration"];
  return c;
}

// The pose's `section` object ("scene", "quality") when --camera is a pose; {} otherwise.
nlohmann::json pose_section(const std::string& path, const char* section) {
  if (path.empty()) return nlohmann::json::object();
  nlohmann::json j = read_camera_source(path);
  if (!is_pose(j) || !j.contains(section)) return nlohmann::json::object();
  if (!j[section].is_object()) throw Error(path, std::string("pose key '") + section + "' must be an object");
  return j[section];
}

std::optional<double> pose_number(const nlohmann::json& section, const char* key, const std::string& path) {
  if (!section.contains(key)) return std::nullopt;
  if (!section[key].is_number()) throw Error(path, std::string("pose key '") + key + "' must be a number");
  return section[key].get<double>();
}

std::optional<std::string> pose_text(const nlohmann::json& section, const char* key, const std::string& path) {
  if (!section.contains(key)) return std::nullopt;
  if (!section[key].is_string()) throw Error(path, std::string("pose key '") + key + "' must be a string");
  return section[key].get<std::string>();
}

double pick(const std::optional<double>& flag, const nlohmann::json& file, const char* key, double fallback,
            const std::string& path) {
  if (flag) return *flag;
  if (file.contains(key)) {
    if (!file[key].is_number()) throw Error(path, std::string("camera key '") + key + "' must be a number");
    return file[key].get<double>();
  }
  return fallback;
}

// "X,Y" or "X,Y,Z" -> numbers; throws Error("--look-at").
std::vector<double> parse_look_at(const std::string& text) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ',')) {
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(d))
      throw Error("--look-at", "'" + text + "' is not X,Y or X,Y,Z (numbers: cells, cells, metres)");
    v.push_back(d);
  }
  if (v.size() < 2 || v.size() > 3) throw Error("--look-at", "'" + text + "' is not X,Y or X,Y,Z");
  return v;
}

// A value checked against its row of the parameter table (voxel/render/params.hpp); the error
// names the row's flag ("--look-at" for look_at_x).
double checked(const std::string& row, double v) {
  const RenderParam& p = render_param(row);
  if (auto e = domain_error(p, v)) throw Error(p.flag.substr(0, p.flag.find(' ')), *e);
  return v;
}

}  // namespace

Camera ViewFlags::camera(const Terrain& terrain) const {
  const TerrainInfo& info = terrain.info();
  nlohmann::json file = camera_file.empty() ? nlohmann::json::object() : read_camera_file(camera_file);
  const double ex = checked("exaggeration", exaggeration.value_or(file.value("exaggeration", 1.0)));
  const bool geographic = lat || lon, look_geo = look_at_lat || look_at_lon;
  // Domains before anything is looked up (a longitude of 200 is wrong whatever the dataset).
  for (const auto& [row, value] : {std::pair{"lat", lat},
                                   {"lon", lon},
                                   {"look_at_lat", look_at_lat},
                                   {"look_at_lon", look_at_lon},
                                   {"look_at_alt", look_at_alt}})
    if (value) checked(row, *value);
  std::optional<GeoRef> geo;
  if (geographic || look_geo) {
    if (geographic && (x || y)) throw Error("--lat", "give either --x/--y or --lat/--lon, not both");
    if (geographic && !(lat && lon)) throw Error(lat ? "--lon" : "--lat", "is missing (give both --lat and --lon)");
    if (look_geo && !(look_at_lat && look_at_lon))
      throw Error(look_at_lat ? "--look-at-lon" : "--look-at-lat", "is missing (give both)");
    geo = georef();
    if (!geo)
      throw Error(geographic ? "--lat" : "--look-at-lat",
                  "needs a dataset with a georeference (manifest crs and geotransform); give cells instead");
  }
  Camera c;
  double convergence = 0;
  // No position from a flag or the file: the dataset's suggested camera, as GET /v1/render
  // without x/y (its heading, pitch and distance too, unless given); no altitude: its altitude.
  const SuggestedCamera sc = suggested_camera(info);
  const bool suggested = !geographic && !x && !y && !file.contains("x") && !file.contains("y");
  if (suggested) {
    c.heading_deg = sc.heading_deg;
    c.pitch_deg = sc.pitch_deg;
    c.distance = sc.distance;
  }
  if (geographic) {
    const auto cells = geo->lonlat_to_cells(*lon, *lat);
    c.x = cells[0];
    c.y = cells[1];
    convergence = geo->convergence_deg(*lon, *lat);  // grid heading = true heading - gamma
  } else {
    c.x = checked("x", pick(x, file, "x", sc.x, camera_file));
    c.y = checked("y", pick(y, file, "y", sc.y, camera_file));
  }
  const bool agl = alt_ref == "agl";
  const double alt_m = checked("alt", pick(alt, file, "alt", agl ? 50 : sc.alt_m, camera_file));
  c.z = metres_to_cells(info, alt_m, ex);
  // A pose's z is the camera's own altitude in cells: exact, where alt went through metres.
  if (!alt && !agl && file.contains("z")) c.z = pick(std::nullopt, file, "z", c.z, camera_file);
  if (agl) {  // as the server: the ground under the camera plus alt (differences of metres_to_cells)
    const double ground = terrain_height_cells(terrain, c.x, c.y, ex);
    if (!std::isfinite(ground)) throw Error("--alt-ref", "the camera is outside the map: no ground for agl");
    c.z = ground + c.z - metres_to_cells(info, 0, ex);
  }
  c.heading_deg = checked("heading", pick(heading, file, "heading", c.heading_deg, camera_file)) - convergence;
  c.pitch_deg = pick(pitch, file, "pitch", c.pitch_deg, camera_file);
  if (!look_at.empty() || look_geo) {
    if (!look_at.empty() && look_geo) throw Error("--look-at", "give either --look-at or --look-at-lat/--look-at-lon");
    if (heading || pitch)
      throw Error(heading ? "--heading" : "--pitch",
                  "a look-at point computes heading and pitch: give one or the other");
    double tx = 0, ty = 0;
    std::optional<double> talt = look_at_alt;
    if (look_geo) {
      const auto cells = geo->lonlat_to_cells(*look_at_lon, *look_at_lat);
      tx = cells[0];
      ty = cells[1];
    } else {
      const auto v = parse_look_at(look_at);
      tx = checked("look_at_x", v[0]);
      ty = checked("look_at_y", v[1]);
      if (v.size() == 3) {
        if (look_at_alt) throw Error("--look-at-alt", "given twice (also as Z of --look-at)");
        talt = v[2];
        if (auto e = domain_error(render_param("look_at_alt"), *talt)) throw Error("--look-at", "Z: " + *e);
      }
    }
    const double tz = talt ? metres_to_cells(info, *talt, ex) : terrain_height_cells(terrain, tx, ty, ex);
    if (!std::isfinite(tz)) throw Error("--look-at", "the point is outside the map: no ground there (give Z)");
    const LookAngles a = look_at_angles(tx - c.x, ty - c.y, tz - c.z);
    c.heading_deg = a.heading_deg;
    c.pitch_deg = a.pitch_deg;
  }
  c.fov_deg = pick(fov, file, "fov", c.fov_deg, camera_file);  // unset: the renderer's defaults (Camera{})
  c.distance = pick(distance, file, "distance", c.distance, camera_file);
  // Whole and within int before the conversion; validate() checks the domain.
  auto size = [&](const std::optional<int>& flag, const char* key, int fallback) {
    double v = flag ? *flag : pick(std::nullopt, file, key, fallback, camera_file);
    if (!(std::abs(v) <= 1e9) || v != std::floor(v))
      throw Error(flag ? std::string("--") + key : camera_file, std::string(key) + " must be a whole number of pixels");
    return int(v);
  };
  c.width = size(width, "width", c.width);
  c.height = size(height, "height", c.height);
  return c;
}

Quality ViewFlags::quality_choice() const {
  // Unset flags: the pose's when --camera is one (a still renders itself again), else balanced.
  const nlohmann::json pq = pose_section(camera_file, "quality");
  Quality q = quality_preset(!quality.empty() ? quality : pose_text(pq, "name", camera_file).value_or("balanced"));
  q.tolerance = tolerance ? tolerance : pose_number(pq, "tolerance", camera_file);
  if (budget_ms && tolerance)
    throw Error("--budget-ms", "give --budget-ms or --tolerance, not both: the budget chooses the tolerance");
  if (budget_ms && q.reference)
    throw Error("--budget-ms", "--quality reference is exact: it has no tolerance to choose");
  return q;
}

bool ViewFlags::preset_given() const {
  return !quality.empty() || pose_text(pose_section(camera_file, "quality"), "name", camera_file).has_value();
}

Scene ViewFlags::scene() const {
  Scene s;
  const nlohmann::json ps = pose_section(camera_file, "scene");  // {} unless --camera is a pose
  const auto pose_colour = [&](const char* key) -> std::optional<Rgb> {
    if (auto t = pose_text(ps, key, camera_file)) return hex_colour(*t, camera_file);
    return std::nullopt;
  };
  if (sky)
    s.sky_flat = hex_colour(*sky, "--sky");
  else
    s.sky_flat = pose_colour("sky");
  s.fog_distance = fog ? fog : pose_number(ps, "fog", camera_file);
  s.vertical_exaggeration = exaggeration.value_or(pose_number(ps, "exaggeration", camera_file).value_or(1.0));
  // checked by validate_scene() (cli_render.cpp), as every scene value
  s.sea_level = sea_level ? sea_level : pose_number(ps, "sea_level", camera_file);
  if (water)
    s.water = hex_colour(*water, "--water");
  else if (auto w = pose_colour("water"))
    s.water = *w;
  if (!curvature.empty())
    s.curvature = curvature == "on";
  else if (auto c = pose_text(ps, "curvature", camera_file)) {
    if (*c != "on" && *c != "off") throw Error(camera_file, "pose key 'curvature' must be \"on\" or \"off\"");
    s.curvature = *c == "on";
  }
  s.refraction = refraction.value_or(pose_number(ps, "refraction", camera_file).value_or(s.refraction));
  // The Earth's radius at the dataset's centre, from its CRS's ellipsoid (map pairs: the mean).
  if (auto geo = georef()) s.earth_radius_m = geo->earth_radius_m();
  return s;
}

}  // namespace voxel
