#pragma once
// Shared pieces of `voxel bench --suite` (docs/accuracy.md): where the source tree and the shared
// data are, the error measures against `reference`, render timing, and memory figures.
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "bench_suite.hpp"
#include "voxel/render/render.hpp"

namespace voxel::bench {

namespace fs = std::filesystem;

struct Paths {
  fs::path source_root;  // the checkout: has docs/, data/, renderer/include/voxel/render/
  fs::path shared_data;  // ../shared/data beside the checkout (may not exist: scenes are skipped)
  fs::path out;          // --out, created
};

// Source root: the first folder holding renderer/include/voxel/render/render.hpp, searched upwards from
// the working directory and then from the executable. Shared data: options.data_dir, else the
// VOXEL_SHARED_DATA environment variable, else <source root>/../shared/data.
Paths locate(const SuiteOptions& options);

// Errors of an image against the reference image of the same camera.
struct ImageError {
  double mae = 0;              // mean absolute error over every channel of every pixel, 0..255
  double psnr = 0;             // dB, peak 255; 99 for identical images
  double depth_off_share = 0;  // share of pixels whose depth differs by > 1 % of the reference
                               // depth (sky against ground counts as off; sky against sky not)
};
ImageError compare(const RenderOutput& image, const RenderOutput& reference);
// Colour against `reference`, depth against `depth_reference` (the suite uses the reference
// quality with one sample per pixel there: exact depth at the pixel centre, since an n x n pixel
// reports its nearest sample's depth).
ImageError compare(const RenderOutput& image, const RenderOutput& reference, const RenderOutput& depth_reference);

struct Timing {
  double median_ms = 0, min_ms = 0;  // render wall time (RenderStats.ms), terrain already loaded
  std::uint64_t depth_steps = 0;
};
// The middle element (the upper one of an even count) of a non-empty sample.
double median(std::vector<double> values);

// An optional warm-up render (tiles loaded, pool started), then `reps` timed renders.
Timing time_render(const Terrain& terrain, const Camera& camera, const Scene& scene, const Quality& quality, int reps,
                   bool warm_up = true);

std::uint64_t vm_rss_kib();     // resident set size of this process (/proc/self/status VmRSS)
nlohmann::json machine_json();  // CPU model, cores, memory, compiler, date
nlohmann::json camera_json(const Camera& c);
void progress(const std::string& line);  // to stderr, so stdout stays clean
double seconds_since_start();

}  // namespace voxel::bench
