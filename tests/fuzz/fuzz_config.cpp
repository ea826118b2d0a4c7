// The server config loader: any JSON object as a config file, then environment overrides.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "voxel/config/config.hpp"
#include "voxel/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    voxel::ServerConfig c = voxel::config_from_json(j, "fuzz.json");
    (void)voxel::config_to_json(c).dump();
  } catch (const voxel::Error&) {
  }
  return 0;
}
