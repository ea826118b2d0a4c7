// The dataset manifest reader: any JSON text; a refusal is a voxel::Error naming the file.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "voxel/core/error.hpp"
#include "voxel/render/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    voxel::Manifest m = voxel::Manifest::from_json(j, "manifest.json");
    voxel::TerrainInfo info = m.info("fuzz");
    for (int k = 0; k < info.levels; ++k) (void)(info.tiles_x(k) + info.tiles_y(k));
    (void)m.to_json().dump();
  } catch (const voxel::Error&) {
  }
  return 0;
}
