// ServerConfig <-> JSON with strict validation: every key checked, unknown keys refused.
#include <cctype>
#include <cmath>
#include <set>

#include "voxel/config/config.hpp"
#include "voxel/core/error.hpp"

namespace voxel {
namespace {

using nlohmann::json;

// Reads the keys of one JSON object, remembering which were seen so unknown ones can be refused.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path, std::string source)
      : j_(j), path_(std::move(path)), source_(std::move(source)) {
    if (!j_.is_object()) fail(path_.empty() ? "config" : path_, "must be a JSON object");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw Error(key, message + " (in " + source_ + ")");
  }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const json* find(const std::string& key) {
    seen_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }

  template <class Int>
  void integer(const std::string& key, Int& out, std::int64_t lo, std::int64_t hi) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_number_integer() && !(v->is_number_float() && std::floor(v->get<double>()) == v->get<double>()))
      fail(key_path(key), "must be an integer, got " + v->dump());
    double d = v->get<double>();
    if (d < double(lo) || d > double(hi))
      fail(key_path(key), v->dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    out = Int(v->get<std::int64_t>());
  }

  void number(const std::string& key, double& out, double lo, double hi) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_number()) fail(key_path(key), "must be a number, got " + v->dump());
    double d = v->get<double>();
    if (!(d > lo) || d > hi)
      fail(key_path(key), v->dump() + " is outside (" + json(lo).dump() + ", " + json(hi).dump() + "]");
    out = d;
  }

  void boolean(const std::string& key, bool& out) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_boolean()) fail(key_path(key), "must be true or false, got " + v->dump());
    out = v->get<bool>();
  }

  void string(const std::string& key, std::string& out) {
    const json* v = find(key);
    if (!v) return;
    if (!v->is_string()) fail(key_path(key), "must be a string, got " + v->dump());
    out = v->get<std::string>();
  }

  void choice(const std::string& key, std::string& out, const std::set<std::string>& allowed) {
    string(key, out);
    if (!allowed.count(out)) {
      std::string list;
      for (auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key_path(key), "\"" + out + "\" is not one of " + list);
    }
  }

  // Call last: any key not read by now is unknown.
  void refuse_unknown() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key()) && it.key() != "$comment") fail(key_path(it.key()), "unknown key");
  }

 private:
  const json& j_;
  std::string path_, source_;
  std::set<std::string> seen_;
};

constexpr std::int64_t kIntMax = 2147483647;

void read_limits(ObjectReader r, ServerLimits& l) {
  r.integer("max_width", l.max_width, 1, 65536);
  r.integer("max_height", l.max_height, 1, 65536);
  r.integer("max_pixels", l.max_pixels, 1, std::int64_t(1) << 28);
  r.number("max_distance", l.max_distance, 0, 1e7);
  r.integer("max_concurrent_renders", l.max_concurrent_renders, 1, 1024);
  r.integer("max_queued_renders", l.max_queued_renders, 0, 65536);
  r.integer("queue_wait_ms", l.queue_wait_ms, 0, 600000);
  r.integer("max_flyover_frames", l.max_flyover_frames, 1, 100000);
  r.integer("max_flyover_pixels", l.max_flyover_pixels, 1, std::int64_t(1) << 28);
  r.integer("max_body_bytes", l.max_body_bytes, 1, std::int64_t(1) << 30);
  r.integer("max_header_bytes", l.max_header_bytes, 1024, 1 << 24);
  r.integer("max_connections", l.max_connections, 1, 900);  // select() in httplib: fds < 1024
  r.integer("max_connections_per_client", l.max_connections_per_client, 1, 900);
  r.refuse_unknown();
}

void read_timeouts(ObjectReader r, ServerTimeouts& t) {
  r.integer("read_s", t.read_s, 1, 3600);
  r.integer("write_s", t.write_s, 1, 3600);
  r.integer("keep_alive_s", t.keep_alive_s, 1, 3600);
  r.integer("body_ms", t.body_ms, 1, 3600000);
  r.integer("drain_s", t.drain_s, 0, 3600);
  r.refuse_unknown();
}

// png.filter ("none" / "adaptive") was the encoder's old key: still read, for one release, as
// png.encoder "fast" / "libpng", with a notice.
void read_png(ObjectReader r, PngServeOptions& p, std::vector<std::string>& notices) {
  r.integer("zlib_level", p.zlib_level, 0, 9);
  const bool has_encoder = r.find("encoder") != nullptr;
  r.choice("encoder", p.encoder, {"fast", "libpng"});
  if (r.find("filter")) {
    if (has_encoder) r.fail(r.key_path("filter"), "is replaced by png.encoder; give png.encoder alone");
    std::string filter;
    r.choice("filter", filter, {"none", "adaptive"});
    p.encoder = filter == "none" ? "fast" : "libpng";
    notices.push_back("png.filter is deprecated and will be refused in the next release: \"filter\": \"" + filter +
                      "\" is read as \"encoder\": \"" + p.encoder + "\"");
  }
  r.refuse_unknown();
}

void read_lane(ObjectReader r, LaneConfig& l) {
  r.number("max_cost", l.max_cost, 0, 1e9);
  r.integer("max_queued", l.max_queued, 0, 65536);
  r.integer("queue_wait_ms", l.queue_wait_ms, 0, 600000);
  r.integer("deadline_ms", l.deadline_ms, 1, 3600000);
  r.integer("render_threads", l.render_threads, 0, 256);
  r.refuse_unknown();
}

void read_lanes(ObjectReader r, LanesConfig& l, const std::string& source) {
  if (const json* v = r.find("interactive")) read_lane(ObjectReader(*v, "lanes.interactive", source), l.interactive);
  if (const json* v = r.find("heavy")) read_lane(ObjectReader(*v, "lanes.heavy", source), l.heavy);
  r.refuse_unknown();
}

void read_output(ObjectReader r, OutputConfig& o) {
  r.choice("default_format", o.default_format, {"png", "jpeg", "webp"});
  r.integer("jpeg_quality", o.jpeg_quality, 1, 100);
  r.integer("webp_quality", o.webp_quality, 1, 100);
  r.string("font", o.font);
  r.refuse_unknown();
}

json lane_json(const LaneConfig& l) {
  return {{"max_cost", l.max_cost},
          {"max_queued", l.max_queued},
          {"queue_wait_ms", l.queue_wait_ms},
          {"deadline_ms", l.deadline_ms},
          {"render_threads", l.render_threads}};
}

// Names become URL path segments and must not reach outside the datasets folder.
bool valid_map_name(const std::string& name) {
  if (name.empty() || name.size() > 128 || name == "." || name == "..") return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return name.find("..") == std::string::npos;
}

void read_maps(const json& list, const std::string& source, std::vector<MapPairConfig>& out) {
  if (!list.is_array()) throw Error("maps", "must be an array of {name, color, height} (in " + source + ")");
  out.clear();
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    ObjectReader r(list[i], "maps[" + std::to_string(i) + "]", source);
    MapPairConfig m;
    r.string("name", m.name);
    r.string("color", m.color);
    r.string("height", m.height);
    r.refuse_unknown();
    if (!valid_map_name(m.name))
      r.fail(r.key_path("name"), "\"" + m.name + "\" must be 1-128 of [A-Za-z0-9._-] without \"..\"");
    if (m.color.empty()) r.fail(r.key_path("color"), "missing colour PNG path");
    if (m.height.empty()) r.fail(r.key_path("height"), "missing height PNG path");
    if (!names.insert(m.name).second) r.fail(r.key_path("name"), "\"" + m.name + "\" is used twice");
    out.push_back(m);
  }
}

// Strings that reach response headers (the instance name, CORS origins): printable ASCII and
// bounded, so that no CR/LF splits a header and no value outgrows every response's head.
constexpr std::size_t kMaxHeaderValue = 256;
std::string header_value_fault(const std::string& s) {
  if (s.size() > kMaxHeaderValue)
    return "is " + std::to_string(s.size()) + " bytes long; at most " + std::to_string(kMaxHeaderValue);
  for (unsigned char ch : s)
    if (ch < 0x20 || ch >= 0x7f)
      return "holds a control or non-ASCII byte (" + std::to_string(ch) + "); it goes into a response header";
  return "";
}

void read_cors(ObjectReader r, CorsConfig& c) {
  if (const json* list = r.find("allowed_origins")) {
    const std::string key = r.key_path("allowed_origins");
    if (!list->is_array()) r.fail(key, "must be an array of origins (\"*\" or \"https://host[:port]\")");
    c.allowed_origins.clear();
    for (const auto& o : *list) {
      if (!o.is_string()) r.fail(key, "must hold strings, got " + o.dump());
      const std::string s = o.get<std::string>();
      if (const std::string fault = header_value_fault(s); !fault.empty()) r.fail(key, "an origin " + fault);
      const auto scheme = s.find("://");
      const bool origin = scheme != std::string::npos && scheme > 0 && s.size() > scheme + 3 &&
                          s.find('/', scheme + 3) == std::string::npos;
      if (s != "*" && !origin) r.fail(key, "\"" + s + "\" is not \"*\" or an origin scheme://host[:port] (no path)");
      c.allowed_origins.push_back(s);
    }
  }
  r.refuse_unknown();
}

}  // namespace

ServerConfig config_from_json(const json& j, const std::string& source) {
  ServerConfig c;
  ObjectReader r(j, "", source);
  r.string("bind", c.bind);
  if (c.bind.empty()) r.fail("bind", "must not be empty");
  r.integer("port", c.port, 0, 65535);
  r.string("datasets", c.datasets);
  if (const json* maps = r.find("maps")) read_maps(*maps, source, c.maps);
  r.integer("threads", c.threads, 1, 1024);
  r.integer("render_threads", c.render_threads, 0, 256);
  r.integer("tile_cache_mb", c.tile_cache_mb, 1, 1048576);
  r.integer("memory_reserve_mb", c.memory_reserve_mb, 0, 65536);
  r.integer("tile_store_mb", c.tile_store_mb, 0, 16777216);
  r.integer("cache_max_age_s", c.cache_max_age_s, 0, kIntMax);
  r.choice("log_level", c.log_level, {"debug", "info", "warn", "error", "off"});
  r.string("instance", c.instance);
  if (const std::string fault = header_value_fault(c.instance); !fault.empty()) r.fail("instance", fault);
  if (const json* p = r.find("png")) read_png(ObjectReader(*p, "png", source), c.png, c.notices);
  if (const json* o = r.find("output")) read_output(ObjectReader(*o, "output", source), c.output);
  if (const json* l = r.find("lanes")) read_lanes(ObjectReader(*l, "lanes", source), c.lanes, source);
  r.boolean("degrade", c.degrade);
  if (const json* l = r.find("limits")) read_limits(ObjectReader(*l, "limits", source), c.limits);
  if (const json* t = r.find("timeouts")) read_timeouts(ObjectReader(*t, "timeouts", source), c.timeouts);
  if (const json* o = r.find("cors")) read_cors(ObjectReader(*o, "cors", source), c.cors);
  r.refuse_unknown();
  if (c.limits.max_pixels < 1) r.fail("limits.max_pixels", "must be >= 1");
  return c;
}

json config_to_json(const ServerConfig& c) {
  json maps = json::array();
  for (auto& m : c.maps) maps.push_back({{"name", m.name}, {"color", m.color}, {"height", m.height}});
  const auto& l = c.limits;
  const auto& t = c.timeouts;
  return {
      {"bind", c.bind},
      {"port", c.port},
      {"datasets", c.datasets},
      {"maps", maps},
      {"threads", c.threads},
      {"render_threads", c.render_threads},
      {"tile_cache_mb", c.tile_cache_mb},
      {"memory_reserve_mb", c.memory_reserve_mb},
      {"tile_store_mb", c.tile_store_mb},
      {"cache_max_age_s", c.cache_max_age_s},
      {"log_level", c.log_level},
      {"instance", c.instance},
      {"png", {{"zlib_level", c.png.zlib_level}, {"encoder", c.png.encoder}}},
      {"output",
       {{"default_format", c.output.default_format},
        {"jpeg_quality", c.output.jpeg_quality},
        {"webp_quality", c.output.webp_quality},
        {"font", c.output.font}}},
      {"lanes", {{"interactive", lane_json(c.lanes.interactive)}, {"heavy", lane_json(c.lanes.heavy)}}},
      {"degrade", c.degrade},
      {"limits",
       {{"max_width", l.max_width},
        {"max_height", l.max_height},
        {"max_pixels", l.max_pixels},
        {"max_distance", l.max_distance},
        {"max_concurrent_renders", l.max_concurrent_renders},
        {"max_queued_renders", l.max_queued_renders},
        {"queue_wait_ms", l.queue_wait_ms},
        {"max_flyover_frames", l.max_flyover_frames},
        {"max_flyover_pixels", l.max_flyover_pixels},
        {"max_body_bytes", l.max_body_bytes},
        {"max_header_bytes", l.max_header_bytes},
        {"max_connections", l.max_connections},
        {"max_connections_per_client", l.max_connections_per_client}}},
      {"timeouts",
       {{"read_s", t.read_s},
        {"write_s", t.write_s},
        {"keep_alive_s", t.keep_alive_s},
        {"body_ms", t.body_ms},
        {"drain_s", t.drain_s}}},
      {"cors", {{"allowed_origins", c.cors.allowed_origins}}},
  };
}

json default_config_json() { return config_to_json(ServerConfig{}); }

}  // namespace voxel
