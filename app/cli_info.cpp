// voxel info: what a dataset or a classic map pair is.
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"

namespace voxel {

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
      std::cout << "  cell size   " << m.cell_size_m[0] << " x " << m.cell_size_m[1] << " m\n"
                << "  periodic    " << (m.periodic ? "yes" : "no") << "\n";
      if (m.extra.contains("crs") && m.extra["crs"].contains("epsg"))
        std::cout << "  crs         EPSG:" << m.extra["crs"]["epsg"] << "\n";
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
