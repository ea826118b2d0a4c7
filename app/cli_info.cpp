// voxel info: what a dataset or a classic map pair is.
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"

namespace voxel {

namespace {

// "EPSG:26913+8228" for a compound CRS (horizontal + vertical), "EPSG:32633" otherwise.
std::string crs_text(const nlohmann::json& crs) {
  auto code = [&](const char* key) {
    return crs.contains(key) && crs[key].is_number_integer() ? crs[key].get<int>() : 0;
  };
  if (const int vertical = code("vertical_epsg"); vertical != 0)
    return "EPSG:" + std::to_string(code("horizontal_epsg")) + "+" + std::to_string(vertical);
  if (const int epsg = code("epsg"); epsg != 0) return "EPSG:" + std::to_string(epsg);
  return "no EPSG code (the manifest's crs.wkt describes it)";
}

// "ft (0.3048 m per unit, from band UnitType 'foot')"; datasets made before the unit was
// recorded say so.
std::string unit_text(const nlohmann::json& elevation) {
  if (!elevation.contains("source_unit") || !elevation["source_unit"].is_string() ||
      !elevation.contains("unit_factor") || !elevation["unit_factor"].is_number())
    return "not recorded (an older dataset: its heights were read as metres)";
  std::string text = elevation["source_unit"].get<std::string>() + " (" +
                     nlohmann::json(elevation["unit_factor"]).dump() + " m per unit";
  if (elevation.contains("unit_from") && elevation["unit_from"].is_string())
    text += ", from " + elevation["unit_from"].get<std::string>();
  return text + ")";
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "describe a dataset folder or a map pair");
  auto target = std::make_shared<std::string>();
  auto map = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("DIR", *target, "dataset folder");
  cmd->add_option("--map", *map, "classic map pair COLOR.png:HEIGHT.png");
  cmd->add_flag("--json", *as_json, "print JSON");
  cmd->callback([target, map, as_json] {
    if (target->empty() == map->empty()) throw Error("DIR", "give a dataset folder or --map COLOR.png:HEIGHT.png");
    nlohmann::json j;
    if (!target->empty()) {
      Manifest m = read_manifest(*target);
      j = m.to_json();
      j["path"] = *target;
      if (*as_json) {
        std::cout << j.dump(2) << "\n";
        return;
      }
      std::cout << "dataset " << *target << "\n"
                << "  size        " << m.width << " x " << m.height << " samples, tile " << m.tile_size << ", "
                << m.levels << " levels\n"
                << "  heights     " << m.bits << "-bit, metres = " << m.offset << " + " << m.scale << " * code, "
                << m.min_m << " .. " << m.max_m << " m, voids filled " << m.voids_filled << "\n"
                << "  nodata      ";
      if (m.nodata_code)
        std::cout << m.nodata_samples << " samples (code " << *m.nodata_code << ", as " << m.nodata_as << ")\n";
      else
        std::cout << "none\n";
      std::cout << "  unit        " << unit_text(m.extra.value("elevation", nlohmann::json::object())) << "\n";
      std::cout << "  cell size   " << m.cell_size_m[0] << " x " << m.cell_size_m[1] << " m\n"
                << "  periodic    " << (m.periodic ? "yes" : "no") << "\n";
      if (m.extra.contains("crs") && m.extra["crs"].is_object())
        std::cout << "  crs         " << crs_text(m.extra["crs"]) << "\n";
      if (m.extra.contains("generator"))
        std::cout << "  generator   " << m.extra["generator"].get<std::string>() << "\n";
      return;
    }
    auto [color, height] = split_map_argument(*map);
    auto terrain =
        open_map_pair(color, height, [](const std::string& s) { std::cerr << "voxel: notice: " << s << "\n"; });
    const TerrainInfo& i = terrain->info();
    j = {{"name", i.name},         {"width", i.width}, {"height", i.height}, {"levels", i.levels},
         {"periodic", i.periodic}, {"min_m", i.min_m}, {"max_m", i.max_m},   {"version", i.version}};
    if (*as_json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << "map pair " << *map << "\n"
              << "  size        " << i.width << " x " << i.height << " cells (1 m), " << i.levels
              << " levels in memory\n"
              << "  heights     " << i.min_m << " .. " << i.max_m << " m\n"
              << "  periodic    yes\n";
  });
}

}  // namespace voxel
