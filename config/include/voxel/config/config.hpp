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
  int read_s = 5;        // whole request head (line + headers) and each body read, >= 1
  int write_s = 10;      // socket write timeout, >= 1
  int keep_alive_s = 5;  // idle keep-alive connection, >= 1
  int body_ms = 10000;   // whole request body must arrive within this, >= 1
  int drain_s = 10;      // on SIGTERM: longest wait for in-flight requests, >= 0
};

// The PNG encoder of views (voxel/codec/png.hpp): "fast" (filter none, ISA-L at level 1, else
// libdeflate, in parts at once) or "libpng" (libpng's adaptive filters, zlib).
struct PngServeOptions {
  int zlib_level = 1;            // 0..9
  std::string encoder = "fast";  // "fast" or "libpng"
};

// Origins allowed to call the API from a browser page (CORS): "*" for any, or exact origins
// "scheme://host[:port]". A request from another origin gets no Access-Control-Allow-Origin.
// None by default: the viewer is served from the same origin and needs none.
struct CorsConfig {
  std::vector<std::string> allowed_origins;
};

// A render lane: renders of its qualities are admitted by cost (RenderGate), cost = megapixels x
// the quality's weight (fast 1, balanced 3, high 12, reference 1000: their measured time ratios).
struct LaneConfig {
  double max_cost = 8;      // cost running at once, > 0 (a costlier render runs alone)
  int max_queued = 16;      // requests waiting for room, >= 0
  int queue_wait_ms = 200;  // longest wait before 503, >= 0
  int deadline_ms = 2000;   // from arrival: a render still running then is cancelled (504), >= 1
  int render_threads = 0;   // threads per render in this lane, 0 = the server's render_threads
};

// `fast` and `balanced` go to the interactive lane, `high` and `reference` to the heavy one, so a
// slow render never holds a slot an interactive view needs.
struct LanesConfig {
  LaneConfig interactive{8, 16, 200, 2000, 0};
  LaneConfig heavy{300, 2, 2000, 10000, 1};
};

// Image formats of GET /v1/render (format=, Accept) and their default qualities.
struct OutputConfig {
  std::string default_format = "png";  // when neither format= nor Accept picks one: png, jpeg, webp
  int jpeg_quality = 85;               // 1..100
  int webp_quality = 85;               // 1..100
  // The TrueType font of overlay texts (labels, title, scale): fonts-dejavu-core's sans face by
  // default (voxel::overlay::kDefaultFont, the same path; a test holds them equal).
  std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
};

struct ServerConfig {
  std::string bind = "127.0.0.1";     // loopback only unless configured (Docker sets 0.0.0.0)
  int port = 8080;                    // 0..65535 (0: any free port)
  std::string datasets = "datasets";  // folder whose sub-folders are datasets; "" for none
  std::vector<MapPairConfig> maps;
  int threads = 16;                  // HTTP worker threads, 1..1024
  int render_threads = 0;            // threads per render, 0 = every core, 0..256
  std::int64_t tile_cache_mb = 512;  // shared tile cache budget, 1..1048576 MiB
  // Memory faulted in at start for the first requests' large buffers (packed tiles, frames,
  // encoders), 0..65536 MiB; 0: none (voxel/core/block_pool.hpp, reserve_blocks).
  std::int64_t memory_reserve_mb = 64;
  // Disk the fast tile stores may take (every dataset's level files), 0..16777216 MiB; 0: no
  // bound. Past it tiles are no longer stored (a warning in the log), renders decode them.
  std::int64_t tile_store_mb = 16384;
  int cache_max_age_s = 3600;      // Cache-Control max-age of renders, >= 0
  std::string log_level = "info";  // "debug", "info", "warn", "error", "off"
  std::string instance;            // replica name in logs and X-Voxel-Instance; "" = host:port
  PngServeOptions png;
  OutputConfig output;
  LanesConfig lanes;
  // An interactive render the full lane would refuse (503) is served at a larger tolerance
  // instead (kDegradeTolerancePx, docs/api.md "Degrade"), outside the lane's count.
  bool degrade = false;
  ServerLimits limits;
  ServerTimeouts timeouts;
  CorsConfig cors;
  // Deprecated keys that were read (each a sentence naming the key and its replacement); the
  // server logs them at start. Not part of the JSON form.
  std::vector<std::string> notices;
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
ServerConfig load_server_config(const std::string& config_path, const EnvLookup& getenv, const ConfigFlags& flags);

}  // namespace voxel
