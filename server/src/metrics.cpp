// Prometheus text exposition (see metrics.hpp).
#include "metrics.hpp"

#include "voxel/core/number_text.hpp"

namespace voxel::server {
namespace {

const std::vector<double> kLatencyBounds = {0.001, 0.0025, 0.005, 0.01, 0.015, 0.025, 0.05,
                                            0.1,   0.25,   0.5,   1,    2.5,   5,     10};

std::string label(const std::string& key, const std::string& value) {
  std::string escaped;
  for (char c : value) {
    if (c == '\\' || c == '"') escaped += '\\';
    if (c == '\n') {
      escaped += "\\n";
      continue;
    }
    escaped += c;
  }
  return key + "=\"" + escaped + "\"";
}

void header(std::string& out, const std::string& name, const std::string& type, const std::string& help) {
  out += "# HELP " + name + " " + help + "\n# TYPE " + name + " " + type + "\n";
}

void sample(std::string& out, const std::string& name, const std::string& labels, double value) {
  out += name + (labels.empty() ? "" : "{" + labels + "}") + " " + number_text(value) + "\n";
}

// A metric of one unlabelled sample: its header and its value.
void single(std::string& out, const std::string& name, const std::string& type, const std::string& help, double value) {
  header(out, name, type, help);
  sample(out, name, "", value);
}

}  // namespace

Histogram::Histogram(std::vector<double> bounds) : bounds_(std::move(bounds)), counts_(bounds_.size() + 1, 0) {}

void Histogram::observe(double seconds) {
  std::size_t i = 0;
  while (i < bounds_.size() && seconds > bounds_[i]) ++i;
  ++counts_[i];
  sum_ += seconds;
  ++count_;
}

void Histogram::write(std::string& out, const std::string& name, const std::string& labels) const {
  std::string sep = labels.empty() ? "" : labels + ",";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i <= bounds_.size(); ++i) {
    cumulative += counts_[i];
    std::string le = i < bounds_.size() ? number_text(bounds_[i]) : "+Inf";
    sample(out, name + "_bucket", sep + label("le", le), double(cumulative));
  }
  sample(out, name + "_sum", labels, sum_);
  sample(out, name + "_count", labels, double(count_));
}

Metrics::Metrics() : render_(kLatencyBounds), encode_(kLatencyBounds), queue_(kLatencyBounds) {}

void Metrics::observe_request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  latency_.try_emplace(route, kLatencyBounds).first->second.observe(seconds);
}

void Metrics::observe_render(double seconds) {
  std::lock_guard lock(mutex_);
  render_.observe(seconds);
}

void Metrics::observe_encode(double seconds) {
  std::lock_guard lock(mutex_);
  encode_.observe(seconds);
}

void Metrics::observe_queue(double seconds) {
  std::lock_guard lock(mutex_);
  queue_.observe(seconds);
}

void Metrics::count_cancelled(bool by_deadline) {
  std::lock_guard lock(mutex_);
  ++(by_deadline ? cancelled_deadline_ : cancelled_client_);
}

void Metrics::count_rejected() {
  std::lock_guard lock(mutex_);
  ++rejected_;
}

void Metrics::count_degraded() {
  std::lock_guard lock(mutex_);
  ++degraded_;
}

std::string Metrics::prometheus_text(const GaugeValues& g) const {
  std::lock_guard lock(mutex_);
  std::string out;
  header(out, "voxel_http_requests_total", "counter", "HTTP requests answered, by route pattern and status.");
  for (auto& [key, n] : requests_)
    sample(out, "voxel_http_requests_total",
           label("route", key.first) + "," + label("status", std::to_string(key.second)), double(n));
  header(out, "voxel_http_request_duration_seconds", "histogram", "Time from request headers to response, by route.");
  for (auto& [route, h] : latency_) h.write(out, "voxel_http_request_duration_seconds", label("route", route));
  header(out, "voxel_render_duration_seconds", "histogram", "Time spent in the renderer per image.");
  render_.write(out, "voxel_render_duration_seconds", "");
  header(out, "voxel_png_encode_duration_seconds", "histogram", "Time spent encoding per image (any format).");
  encode_.write(out, "voxel_png_encode_duration_seconds", "");
  header(out, "voxel_encode_duration_seconds", "histogram", "Time spent encoding per image (PNG, JPEG, WebP).");
  encode_.write(out, "voxel_encode_duration_seconds", "");
  header(out, "voxel_render_queue_seconds", "histogram", "Wait for the render lane and slot per image.");
  queue_.write(out, "voxel_render_queue_seconds", "");
  header(out, "voxel_renders_cancelled_total", "counter", "Renders stopped: deadline passed (504) or client gone.");
  sample(out, "voxel_renders_cancelled_total", label("reason", "deadline"), double(cancelled_deadline_));
  sample(out, "voxel_renders_cancelled_total", label("reason", "client_gone"), double(cancelled_client_));
  single(out, "voxel_renders_rejected_total", "counter", "Renders refused with 503 past the concurrency limit.",
         double(rejected_));
  single(out, "voxel_renders_degraded_total", "counter",
         "Interactive renders served at a larger tolerance instead of a 503 (degrade: true).", double(degraded_));
  single(out, "voxel_renders_in_flight", "gauge", "Renders running now.", g.renders_running);
  single(out, "voxel_renders_waiting", "gauge", "Renders waiting for a slot now.", g.renders_waiting);
  single(out, "voxel_ready", "gauge", "1 while the server accepts traffic, 0 while starting or draining.",
         g.ready ? 1 : 0);
  single(out, "voxel_tile_cache_hits_total", "counter", "Tile cache lookups answered from memory.",
         double(g.cache.hits));
  single(out, "voxel_tile_cache_misses_total", "counter", "Tile cache lookups that loaded a tile.",
         double(g.cache.misses));
  single(out, "voxel_tile_cache_evictions_total", "counter", "Tiles evicted to stay within the budget.",
         double(g.cache.evictions));
  single(out, "voxel_tile_cache_bytes", "gauge", "Bytes of decoded tiles held by the cache.", double(g.cache.bytes));
  single(out, "voxel_tile_cache_budget_bytes", "gauge", "Tile cache memory budget.", double(g.cache.budget));
  single(out, "voxel_tile_cache_entries", "gauge", "Tiles held by the cache.", double(g.cache.entries));
  single(out, "voxel_tile_png_decodes_total", "counter", "Dataset tiles decoded from their PNG files.",
         double(g.tiles_read.png_decodes));
  header(out, "voxel_tile_store_reads_total", "counter", "Dataset tiles read from a fast store instead of PNGs.");
  sample(out, "voxel_tile_store_reads_total", label("store", "texels"), double(g.tiles_read.texel_store_reads));
  sample(out, "voxel_tile_store_reads_total", label("store", "tiles"), double(g.tiles_read.tile_store_reads));
  return out;
}

}  // namespace voxel::server
