#include <cctype>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/map_pair.hpp"

namespace voxel {

void ViewFlags::add_to(CLI::App& cmd) {
  cmd.add_option("--map", map, "classic map pair COLOR.png:HEIGHT.png");
  cmd.add_option("--dataset", dataset, "dataset folder (manifest.json + tiles)");
  cmd.add_option("--camera", camera_file, "JSON camera file (keys as the flags); flags override it");
  cmd.add_option("--x", x, "camera x in cells");
  cmd.add_option("--y", y, "camera y in cells");
  cmd.add_option("--alt", alt, "camera altitude in metres (map pairs: cells)");
  cmd.add_option("--heading", heading, "degrees clockwise from north (-y)");
  cmd.add_option("--pitch", pitch, "degrees, positive looks up, in (-90, 90)");
  cmd.add_option("--fov", fov, "horizontal field of view in degrees, in (0, 180)");
  cmd.add_option("--width", width, "output width in pixels");
  cmd.add_option("--height", height, "output height in pixels");
  cmd.add_option("--distance", distance, "draw distance in cells");
  cmd.add_option("--quality", quality, "fast|balanced|high|reference");
  cmd.add_option("--sky", sky, "flat sky colour RRGGBB (default: a gradient)");
  cmd.add_option("--fog", fog, "fog distance in cells (default: no fog)");
  cmd.add_option("--exaggeration", exaggeration, "vertical exaggeration (default 1)");
  cmd.add_option("--threads", threads, "render threads (0: every core)");
}

std::shared_ptr<Terrain> ViewFlags::open_terrain() const {
  if (map.empty() == dataset.empty()) throw Error("--map", "give exactly one of --map COLOR.png:HEIGHT.png or --dataset DIR");
  if (!map.empty()) {
    auto [color, height] = split_map_argument(map);
    return open_map_pair(color, height, [](const std::string& m) { std::cerr << "voxel: notice: " << m << "\n"; });
  }
  return open_dataset(dataset, std::make_shared<TileCache>(std::uint64_t(1) << 30));
}

Rgb parse_hex_color(const std::string& text, const std::string& param) {
  std::string s = !text.empty() && text[0] == '#' ? text.substr(1) : text;
  if (s.size() != 6 || !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isxdigit(c); }))
    throw Error(param, "'" + text + "' is not a colour RRGGBB (six hex digits)");
  unsigned v = std::stoul(s, nullptr, 16);
  return {std::uint8_t(v >> 16), std::uint8_t(v >> 8), std::uint8_t(v)};
}

namespace {

nlohmann::json read_camera_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(path, "cannot open the camera file");
  std::stringstream s;
  s << f.rdbuf();
  auto j = nlohmann::json::parse(s.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw Error(path, "camera file is not a JSON object");
  return j;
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

}  // namespace

Camera ViewFlags::camera(const Terrain& terrain) const {
  const TerrainInfo& info = terrain.info();
  nlohmann::json file = camera_file.empty() ? nlohmann::json::object() : read_camera_file(camera_file);
  const double ex = exaggeration.value_or(file.value("exaggeration", 1.0));
  Camera c;
  c.x = pick(x, file, "x", info.width / 2.0, camera_file);
  c.y = pick(y, file, "y", info.height / 2.0, camera_file);
  c.z = metres_to_cells(info, pick(alt, file, "alt", info.max_m + 50, camera_file), ex);
  c.heading_deg = pick(heading, file, "heading", 0, camera_file);
  c.pitch_deg = pick(pitch, file, "pitch", 0, camera_file);
  c.fov_deg = pick(fov, file, "fov", 90, camera_file);
  c.distance = pick(distance, file, "distance", 1000, camera_file);
  auto size = [&](const std::optional<int>& flag, const char* key, int fallback) {
    double v = flag ? *flag : pick(std::nullopt, file, key, fallback, camera_file);
    if (!(v >= 1 && v <= 1e6) || v != std::floor(v)) throw Error(key, "must be a whole number of pixels >= 1");
    return int(v);
  };
  c.width = size(width, "width", 640);
  c.height = size(height, "height", 480);
  return c;
}

Scene ViewFlags::scene() const {
  Scene s;
  if (!sky.empty()) s.sky_flat = parse_hex_color(sky, "--sky");
  if (fog) s.fog_distance = *fog;
  if (exaggeration) s.vertical_exaggeration = *exaggeration;
  return s;
}

}  // namespace voxel
