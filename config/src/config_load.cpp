// Where a config comes from: the file, then environment variables, then flags.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "voxel/config/config.hpp"
#include "voxel/core/error.hpp"

namespace voxel {
namespace {

using nlohmann::json;

struct EnvKey {
  const char* variable;
  const char* key;
  bool numeric;
};

constexpr EnvKey kEnvKeys[] = {
    {"VOXEL_BIND", "/bind", false},
    {"VOXEL_PORT", "/port", true},
    {"VOXEL_DATASETS", "/datasets", false},
    {"VOXEL_THREADS", "/threads", true},
    {"VOXEL_RENDER_THREADS", "/render_threads", true},
    {"VOXEL_TILE_CACHE_MB", "/tile_cache_mb", true},
    {"VOXEL_MEMORY_RESERVE_MB", "/memory_reserve_mb", true},
    {"VOXEL_TILE_STORE_MB", "/tile_store_mb", true},
    {"VOXEL_LOG_LEVEL", "/log_level", false},
    {"VOXEL_INSTANCE", "/instance", false},
    {"VOXEL_MAX_CONCURRENT_RENDERS", "/limits/max_concurrent_renders", true},
};

// Integers only: every numeric override is a count, a port or a size.
json parse_integer(const std::string& text, const std::string& subject) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw Error(subject, "\"" + text + "\" is not an integer");
  return v;
}

// Re-validates after one override so its error names the variable or flag, not the key.
void check_override(const json& j, const std::string& subject) {
  try {
    config_from_json(j, subject.rfind("--", 0) == 0 ? "command line" : "environment");
  } catch (const Error& e) {
    throw Error(subject, e.what());
  }
}

}  // namespace

json read_config_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw Error(path, std::string("not valid JSON: ") + e.what());
  }
}

EnvLookup process_environment() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (!v) return std::nullopt;
    return std::string(v);
  };
}

void apply_environment(json& j, const EnvLookup& getenv) {
  for (const auto& e : kEnvKeys) {
    auto value = getenv(e.variable);
    if (!value) continue;
    j[json::json_pointer(e.key)] = e.numeric ? parse_integer(*value, e.variable) : json(*value);
    check_override(j, e.variable);
  }
}

ServerConfig load_server_config(const std::string& config_path, const EnvLookup& getenv, const ConfigFlags& flags) {
  json j = config_path.empty() ? default_config_json() : read_config_file(config_path);
  const std::string source = config_path.empty() ? "built-in defaults" : config_path;
  config_from_json(j, source);  // the file's own errors name the file and key
  apply_environment(j, getenv);
  if (flags.bind) {
    j["bind"] = *flags.bind;
    check_override(j, "--bind");
  }
  if (flags.port) {
    j["port"] = *flags.port;
    check_override(j, "--port");
  }
  if (flags.datasets) {
    j["datasets"] = *flags.datasets;
    check_override(j, "--datasets");
  }
  return config_from_json(j, source);
}

}  // namespace voxel
