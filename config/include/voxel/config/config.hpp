#pragma once
// Configuration of `voxel serve`: the JSON file (config/voxel.json is the documented default),
// then environment variables, then command-line flags, each overriding the one before.
//
// Every key is validated; an error is a voxel::Error whose subject names the key as a dotted path
// ("limits.max_width") or, for an override, the variable or flag ("VOXEL_PORT", "--port").
// Unknown keys are errors too (a typo must not silently fall back to a default).
// Relative paths are taken relative to the working directory of the process.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace voxel {

// A classic map pair (colour PNG + height PNG) served under `name`.
struct MapPairConfig {
  std::string name, color, height;
};

struct ServerLimits {
  int max_width = 3840, max_height = 2160;        // pixels per side, >= 1
  std::int64_t max_pixels = 3840 * 2160;          // width * height, >= 1
  double max_distance = 100000;                   // draw distance in cells, > 0
  int max_concurrent_renders = 4;                 // renders running at once, >= 1
  int max_queued_renders = 8;                     // requests allowed to wait for a slot, >= 0
  int queue_wait_ms = 200;                        // longest wait for a slot before 503, >= 0
  int max_flyover_frames = 600;                   // frames per POST /v1/flyover, >= 1
  std::int64_t max_flyover_pixels = 1920 * 1080;  // pixels per flyover frame, >= 1
  std::int64_t max_body_bytes = 1 << 20;          // request body, >= 1 (413 above)
  int max_header_bytes = 65536;                   // request line + headers, >= 1024 (431 above)
  int max_connections = 512;                      // open connections in all, 1..900
  int max_connections_per_client = 128;           // open connections per client address, >= 1
};

struct ServerTimeouts {
  int read_s = 5;         // whole request head (line + headers) and each body read, >= 1
  int write_s = 10;       // socket write timeout, >= 1
  int keep_alive_s = 5;   // idle keep-alive connection, >= 1
  int body_ms = 10000;    // whole request body must arrive within this, >= 1
  int drain_s = 10;       // on SIGTERM: longest wait for in-flight requests, >= 0
};

struct PngServeOptions {
  int zlib_level = 1;         // 0..9
  bool filter_none = true;    // "none" or "adaptive"
};

struct ServerConfig {
  std::string bind = "0.0.0.0";
  int port = 8080;                  // 0..65535 (0: any free port)
  std::string datasets = "datasets";  // folder whose sub-folders are datasets; "" for none
  std::vector<MapPairConfig> maps;
  int threads = 16;                 // HTTP worker threads, 1..1024
  int render_threads = 0;           // threads per render, 0 = every core, 0..256
  std::int64_t tile_cache_mb = 512; // shared tile cache budget, 1..1048576 MiB
  int cache_max_age_s = 3600;       // Cache-Control max-age of renders, >= 0
  std::string log_level = "info";   // "debug", "info", "warn", "error", "off"
  std::string instance;             // replica name in logs and X-Voxel-Instance; "" = host:port
  PngServeOptions png;
  ServerLimits limits;
  ServerTimeouts timeouts;
};

// The built-in defaults as JSON (identical to config/voxel.json; a test checks that).
nlohmann::json default_config_json();

// Validates a complete or partial config object (missing keys keep their defaults).
// `source` names the file in error messages.
ServerConfig config_from_json(const nlohmann::json& j, const std::string& source);
nlohmann::json config_to_json(const ServerConfig& config);

// Reads and validates a config file (Error naming the file when missing or not JSON).
nlohmann::json read_config_file(const std::string& path);

// Environment variables that override keys: VOXEL_BIND, VOXEL_PORT, VOXEL_DATASETS,
// VOXEL_THREADS, VOXEL_RENDER_THREADS, VOXEL_TILE_CACHE_MB, VOXEL_LOG_LEVEL, VOXEL_INSTANCE,
// VOXEL_MAX_CONCURRENT_RENDERS. `getenv` returns nullopt for an unset variable.
using EnvLookup = std::function<std::optional<std::string>(const std::string& name)>;
EnvLookup process_environment();
void apply_environment(nlohmann::json& j, const EnvLookup& getenv);

// Flags of `voxel serve`; unset ones leave the config alone.
struct ConfigFlags {
  std::optional<std::string> bind, datasets;
  std::optional<int> port;
};

// File (or the defaults when `config_path` is empty), then environment, then flags.
ServerConfig load_server_config(const std::string& config_path, const EnvLookup& getenv,
                                const ConfigFlags& flags);

}  // namespace voxel
