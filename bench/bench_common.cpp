#include "bench_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>
#include <vector>

#include "voxel/core/error.hpp"

namespace voxel::bench {

namespace {

const auto kStart = std::chrono::steady_clock::now();

bool is_source_root(const fs::path& p) { return fs::exists(p / "renderer/include/voxel/render/render.hpp"); }

fs::path find_upwards(fs::path from) {
  std::error_code ec;
  from = fs::weakly_canonical(from, ec);
  for (fs::path p = from; !p.empty(); p = p.parent_path()) {
    if (is_source_root(p)) return p;
    if (p == p.parent_path()) break;
  }
  return {};
}

std::string first_line_with(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return line;
  return {};
}

}  // namespace

Paths locate(const SuiteOptions& options) {
  Paths p;
  p.source_root = find_upwards(fs::current_path());
  if (p.source_root.empty()) {
    std::error_code ec;
    p.source_root = find_upwards(fs::read_symlink("/proc/self/exe", ec).parent_path());
  }
  if (p.source_root.empty())
    throw Error("--suite",
                "cannot find the source tree (a folder with renderer/include/voxel/render/render.hpp) above " +
                    fs::current_path().string() + " or the executable; run from the checkout");
  if (!options.data_dir.empty())
    p.shared_data = options.data_dir;
  else if (const char* env = std::getenv("VOXEL_SHARED_DATA"); env && *env)
    p.shared_data = env;
  else
    p.shared_data = p.source_root.parent_path() / "shared" / "data";
  p.out = options.out_dir;
  std::error_code ec;
  fs::create_directories(p.out, ec);
  if (ec || !fs::is_directory(p.out))
    throw Error("--out", "cannot create folder '" + options.out_dir + "': " + ec.message());
  return p;
}

ImageError compare(const RenderOutput& a, const RenderOutput& ref) { return compare(a, ref, ref); }

ImageError compare(const RenderOutput& a, const RenderOutput& ref, const RenderOutput& depth_ref) {
  if (a.image.width != ref.image.width || a.image.height != ref.image.height)
    throw Error("compare", "images differ in size");
  ImageError e;
  double abs_sum = 0, sq_sum = 0;
  for (std::size_t i = 0; i < a.image.rgb.size(); ++i) {
    const double d = double(a.image.rgb[i]) - double(ref.image.rgb[i]);
    abs_sum += std::abs(d);
    sq_sum += d * d;
  }
  const double n = double(a.image.rgb.size());
  e.mae = abs_sum / n;
  const double mse = sq_sum / n;
  e.psnr = mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
  if (!a.depth.depth.empty() && a.depth.depth.size() == depth_ref.depth.depth.size()) {
    std::size_t off = 0;
    for (std::size_t i = 0; i < a.depth.depth.size(); ++i) {
      const float d = a.depth.depth[i], r = depth_ref.depth.depth[i];
      const bool sky_d = std::isinf(d), sky_r = std::isinf(r);
      if (sky_d != sky_r || (!sky_r && std::abs(d - r) > 0.01f * r)) ++off;
    }
    e.depth_off_share = double(off) / double(a.depth.depth.size());
  }
  return e;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

Timing time_render(const Terrain& terrain, const Camera& camera, const Scene& scene, const Quality& quality, int reps,
                   bool warm_up) {
  if (warm_up) render(terrain, camera, scene, quality);
  std::vector<double> ms;
  Timing t;
  for (int i = 0; i < reps; ++i) {
    RenderOutput out = render(terrain, camera, scene, quality);
    ms.push_back(out.stats.ms);
    t.depth_steps = out.stats.depth_steps;
  }
  t.median_ms = median(ms);
  t.min_ms = *std::min_element(ms.begin(), ms.end());
  return t;
}

std::uint64_t vm_rss_kib() {
  const std::string line = first_line_with("/proc/self/status", "VmRSS:");
  return line.empty() ? 0 : std::strtoull(line.c_str() + 6, nullptr, 10);
}

nlohmann::json machine_json() {
  std::string cpu = first_line_with("/proc/cpuinfo", "model name");
  if (auto colon = cpu.find(':'); colon != std::string::npos) cpu = cpu.substr(colon + 2);
  const std::string mem = first_line_with("/proc/meminfo", "MemTotal:");
  std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return {{"cpu", cpu},
          {"cores", std::thread::hardware_concurrency()},
          {"mem_total_kib", mem.empty() ? 0 : std::strtoull(mem.c_str() + 9, nullptr, 10)},
          {"compiler", std::string("g++ ") + __VERSION__},
          {"date", date},
          {"note", "shared, noisy 2-core VM: compare ratios, not absolute times"}};
}

nlohmann::json camera_json(const Camera& c) {
  return {{"x", c.x},
          {"y", c.y},
          {"z_cells", c.z},
          {"heading", c.heading_deg},
          {"pitch", c.pitch_deg},
          {"fov", c.fov_deg},
          {"distance", c.distance}};
}

void progress(const std::string& line) {
  char stamp[16];
  std::snprintf(stamp, sizeof stamp, "[%6.1f s] ", seconds_since_start());
  std::cerr << stamp << line << std::endl;
}

double seconds_since_start() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - kStart).count();
}

}  // namespace voxel::bench
