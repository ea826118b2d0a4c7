// voxel render: one still (PNG, JPEG or WebP by the --out extension) from a camera given by flags
// or a JSON camera file.
#include <iostream>

#include "commands.hpp"
#include "error_names.hpp"
#include "overlay_flags.hpp"
#include "progress.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/atomic_file.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/overlay/overlay.hpp"
#include "voxel/render/budget.hpp"
#include "voxel/render/params.hpp"
#include "voxel/render/pose.hpp"

namespace voxel {

namespace {

// Files are written once and kept, so the CLI's PNGs trade time for size: libpng at zlib level 6
// with its adaptive filters (the server's default is the fast encoder).
const codec::PngOptions kFilePng{codec::PngEncoder::libpng, 6, 1, {}};

void render_and_write(const Terrain& terrain, const Camera& camera, const Scene& scene, const Quality& quality_in,
                      const ViewFlags& flags, const std::string& out, codec::ImageFormat format, int image_quality,
                      const std::string& depth_out, const overlay::Spec& overlays, const std::string& pose_out) {
  RenderOptions options;
  options.threads = flags.threads;
  options.want_depth = !depth_out.empty() || overlays.any();  // labels and the scale bar read depth
  options.pace_ms = flags.budget_ms;                          // a budget paces the sweep by the clock (docs/camera.md)
  RenderOutput result = render(terrain, camera, scene, quality_in, options);
  Quality quality = quality_in;  // a paced render's pose names the mean tolerance it swept with
  if (result.stats.tolerance_widest > 0) quality.tolerance = result.stats.tolerance_mean;
  if (overlays.any())
    for (const std::string& w : overlay::apply(result.image, terrain, camera, scene, result.depth, overlays).warnings)
      std::cerr << "voxel render: warning: " << w << "\n";
  // Every still carries its pose (docs/api.md); --pose-out writes the same JSON beside it.
  const std::string dataset = flags.dataset.empty() ? flags.map : flags.dataset;
  const std::string pose = pose_json(dataset, terrain.info(), camera, scene, quality).dump();
  codec::PngOptions png = kFilePng;
  png.pose = pose;
  if (format == codec::ImageFormat::png) {
    codec::write_png(out, result.image, png);
  } else {
    codec::EncodeOptions eo;
    eo.quality = image_quality;
    eo.threads = flags.threads;
    eo.pose = pose;
    write_file_atomically(out, codec::encode(result.image, format, eo));
  }
  if (!pose_out.empty()) {
    const std::string text = pose + "\n";
    write_file_atomically(pose_out, std::vector<std::uint8_t>(text.begin(), text.end()));
  }
  if (!depth_out.empty()) {
    GreyImage d;
    d.width = result.depth.width;
    d.height = result.depth.height;
    d.bits = 16;
    d.value.resize(result.depth.depth.size());
    for (std::size_t i = 0; i < d.value.size(); ++i) {
      double v = result.depth.depth[i] / camera.distance;
      d.value[i] = std::uint16_t(std::isfinite(v) ? std::clamp(v, 0.0, 1.0) * 65534 + 0.5 : 65535);
    }
    codec::write_png(depth_out, d, png);
  }
  // A view that shows nothing still renders (exit 0) and says so, also with -q (as ingest's warnings).
  for (const std::string& w : view_warnings(result.stats)) std::cerr << "voxel render: warning: " << w << "\n";
  if (cli::quiet()) return;
  std::cout << out << "  (" << camera.width << "x" << camera.height << ", " << quality.name << ", tolerance "
            << (result.stats.tolerance_widest > 0
                    ? "up to " + number_text(result.stats.tolerance_widest) + " (mean " + tolerance_text(quality) + ")"
                    : tolerance_text(quality))
            << ", " << result.stats.ms << " ms, " << result.stats.tiles_used << " tiles)\n";
}

// --budget-ms: a one-shot process has no renders of this view yet, so two probes (1 and 16 px,
// not written) fit the cost model before the tolerance of the render it writes is chosen; of the
// named preset, or without --quality of every preset of the budget's ladder, which then picks
// the preset too (as the server does).
Quality within_budget(const Terrain& terrain, const Camera& camera, const Scene& scene, Quality quality,
                      const ViewFlags& flags, bool preset_given) {
  CostModels models;
  RenderOptions options;
  options.threads = flags.threads;
  const std::vector<std::string> presets = preset_given ? std::vector{quality.name} : budget_ladder();
  for (const std::string& preset : presets) {
    Quality probe = quality_preset(preset);
    CostModel& model = models.at(cost_model_key("", camera.width, camera.height, preset));
    for (double t : {1.0, 16.0}) {
      probe.tolerance = t;
      model.observe(t, render(terrain, camera, scene, probe, options).stats.ms);
    }
  }
  if (preset_given) {
    quality.tolerance =
        models.at(cost_model_key("", camera.width, camera.height, quality.name)).choose(*flags.budget_ms);
    return quality;
  }
  const BudgetChoice choice = choose_preset_and_tolerance(models, "", camera.width, camera.height, *flags.budget_ms);
  quality = quality_preset(choice.preset);
  quality.tolerance = choice.tolerance;
  return quality;
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "render a still (PNG, JPEG or WebP)");
  auto flags = std::make_shared<ViewFlags>();
  auto out = std::make_shared<std::string>();
  auto depth_out = std::make_shared<std::string>();
  auto pose_out = std::make_shared<std::string>();
  auto jpeg_quality = std::make_shared<int>(85);
  flags->add_to(*cmd);
  auto overlay_flags = std::make_shared<OverlayFlags>();
  overlay_flags->add_to(*cmd);
  cmd->add_option("--out", *out, "output image: FILE.png, FILE.jpg (or .jpeg) or FILE.webp")->required();
  cmd->add_option("--jpeg-quality", *jpeg_quality, "JPEG/WebP quality 1..100 (default 85)");
  cmd->add_option("--depth-out", *depth_out, "also write depth as a 16-bit PNG (depth / distance * 65535; sky 65535)");
  cmd->add_option("--pose-out", *pose_out,
                  "also write the still's pose JSON (as in its metadata; --camera reads it back)");
  cmd->callback([flags, out, depth_out, pose_out, jpeg_quality, overlay_flags] {
    // Everything about the input first (a voxel::Error: exit 2 in main), then the work (exit 1).
    auto format = codec::format_from_path(*out);
    if (!format) throw Error("--out", "\"" + *out + "\" must end in .png, .jpg, .jpeg or .webp");
    if (auto e = domain_error(render_param("jpeg_quality"), *jpeg_quality)) throw Error("--jpeg-quality", *e);
    Quality quality = flags->quality_choice();
    Scene scene = flags->scene();
    auto terrain = flags->open_terrain();
    Camera camera = flags->camera(*terrain);
    validate(camera);  // the renderer's own checks, before any work (errors name the flag: main.cpp)
    validate_scene(scene);
    const overlay::Spec overlays = overlay_flags->spec(flags->georef(), camera);
    if (cli::verbose())
      std::cerr << "voxel render: camera x " << camera.x << " y " << camera.y << " z " << camera.z << " cells, heading "
                << camera.heading_deg << ", pitch " << camera.pitch_deg << "\n";
    try {
      if (flags->budget_ms) quality = within_budget(*terrain, camera, scene, quality, *flags, flags->preset_given());
      render_and_write(*terrain, camera, scene, quality, *flags, *out, *format, *jpeg_quality, *depth_out, overlays,
                       *pose_out);
    } catch (const Error& e) {
      std::cerr << "voxel render: error: " << cli::error_text(e) << "\n";
      throw CLI::RuntimeError(cli::kExitFailure);
    }
  });
}

}  // namespace voxel
