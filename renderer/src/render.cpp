#include "voxel/render/render.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>

#include "cancel.hpp"
#include "strip.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/core/thread_pool.hpp"
#include "voxel/render/params.hpp"
#include "voxel/render/texel.hpp"

namespace voxel {

void validate_scene(const Scene& scene) {
  // The domains are the parameter table's (params.cpp); fog's is (0, inf), as its message says.
  if (scene.fog_distance && domain_error(render_param("fog"), *scene.fog_distance))
    throw Error("scene.fog_distance", number_text(*scene.fog_distance) + " must be a distance > 0 cells");
  if (scene.sea_level) {
    if (!std::isfinite(*scene.sea_level)) throw Error("scene.sea_level", "must be a finite height in metres");
    if (auto e = domain_error(render_param("sea_level"), *scene.sea_level)) throw Error("scene.sea_level", *e);
  }
  if (auto e = domain_error(render_param("refraction"), scene.refraction)) throw Error("scene.refraction", *e);
  if (!(std::isfinite(scene.earth_radius_m) && scene.earth_radius_m > 0))
    throw Error("scene.earth_radius_m", "must be a radius > 0 metres");
  if (auto e = domain_error(render_param("exaggeration"), scene.vertical_exaggeration))
    throw Error("scene.vertical_exaggeration", *e);
}

namespace {

// Sky per sample row: flat, or from the horizon colour up to the zenith colour at 60 degrees.
std::vector<Pixel> sky_rows(const Scene& scene, const View& view, int rows, int n) {
  std::vector<Pixel> sky(rows);
  for (int r = 0; r < rows; ++r) {
    if (scene.sky_flat) {
      sky[r] = pack_rgb(*scene.sky_flat);
      continue;
    }
    const double slope = (view.horizon * n - (r + 0.5)) / (view.focal * n);
    // NaN (a fov so small that F overflows) reads as the horizon colour.
    const double t = std::isnan(slope) ? 0.0 : std::clamp(std::atan(slope) / (std::numbers::pi / 3), 0.0, 1.0);
    auto m = [&](std::uint8_t a, std::uint8_t b) { return std::uint8_t(a + (b - a) * t + 0.5); };
    sky[r] = pack_rgb({m(scene.sky_horizon.r, scene.sky_zenith.r), m(scene.sky_horizon.g, scene.sky_zenith.g),
                       m(scene.sky_horizon.b, scene.sky_zenith.b)});
  }
  return sky;
}

}  // namespace

double metres_to_cells(const TerrainInfo& info, double metres, double exaggeration) {
  return metres * exaggeration / info.cell_size_m;
}

namespace {

// A paced render starts at 1 px when no tolerance is given (its levels are pinned for one).
Quality with_start_tolerance(const Quality& q, const RenderOptions& options) {
  Quality out = q;
  if (options.pace_ms && !out.tolerance && !out.reference) out.tolerance = 1.0;
  return out;
}

}  // namespace

RenderOutput render(const Terrain& terrain, const Camera& camera_in, const Scene& scene, const Quality& quality_in,
                    const RenderOptions& options) {
  const Quality quality = with_start_tolerance(quality_in, options);
  validate(camera_in, options.limits);
  validate_scene(scene);
  if (quality.supersample < 1 || quality.supersample > 8) throw Error("quality.supersample", "must be in [1, 8]");
  if (!quality.reference && !(quality.step_min > 0 || quality.step_growth > 0))
    throw Error("quality.step_min", "step_min or step_growth must be > 0");
  if (!quality.reference && !(quality.step_increment >= 0 && std::isfinite(quality.step_increment)))
    throw Error("quality.step_increment", "must be >= 0");
  if (!quality.reference && !(quality.span_shift >= 0 && quality.span_shift < 1))
    throw Error("quality.span_shift", "must be in [0, 1)");
  if (quality.tolerance)  // the parameter table's domain; `reference` ignores a valid one
    if (auto e = domain_error(render_param("tolerance"), *quality.tolerance)) throw Error("quality.tolerance", *e);
  const auto start = std::chrono::steady_clock::now();
  const TerrainInfo& info = terrain.info();

  Camera camera = camera_in;
  // Periodic maps: x = 1e12 renders as x mod W; far off a bounded map: as the nearest all-sky spot.
  camera = reduce_position(camera, info.width, info.height, info.periodic);
  const View view(camera);
  const int n = quality.supersample;
  const JobPriority priority = options.background ? JobPriority::background : JobPriority::interactive;
  PinnedView pinned(terrain, camera, view, quality, scene.vertical_exaggeration, n, {options.threads, priority});
  pinned.set_water(scene.sea_level, scene.water);

  RenderContext cx;
  cx.terrain = &pinned;
  cx.camera = &camera;
  cx.view = &view;
  cx.scene = &scene;
  cx.quality = &quality;
  cx.n = n;
  cx.cam_x = camera.x;
  cx.cam_y = camera.y;
  cx.sky = sky_rows(scene, view, camera.height * n, n);
  cx.fog_color = scene.sky_flat ? *scene.sky_flat : scene.sky_horizon;
  if (scene.fog_distance) cx.inv_fog2 = 1.0 / (*scene.fog_distance * *scene.fog_distance);
  cx.curvature = curvature_per_cell2(scene, terrain.info());

  RenderOutput result;
  result.image = Image(camera.width, camera.height, Image::Uninitialized{});  // every pixel written by a strip
  if (options.want_depth) result.depth = DepthImage(camera.width, camera.height);
  DepthImage* depth = options.want_depth ? &result.depth : nullptr;
  double lipschitz = 0;
  if (quality.reference) {
    pinned.pin_tiles();
    pinned.build_slope_blocks();
    lipschitz = pinned.lipschitz();
  }

  if (!quality.reference) {
    pinned.pin_texels();
    cx.depths = depth_schedule(quality, pinned, std::min(camera.near, camera.distance), camera.distance);
    drop_hidden_steps(cx.depths,
                      hidden_depth(view.horizon * n, view.focal * n, camera.height * n, camera.z, pinned.z_max()));
  }

  // Strips of output columns: each strip's column-major buffer up to about 1 MB (a core's L2),
  // and at least eight strips so that uneven ones balance out over the cores. Wide strips pay: a
  // depth step's set-up is per strip, and a longer run of columns is a longer stream of reads
  // (docs/performance.md has the times by strip width).
  const int rows = camera.height * n;
  const int fit = std::max(1, int(262144 / (std::int64_t(rows) * n)));
  const int strip = std::clamp(std::min(fit, (camera.width + 7) / 8), 4, 256);
  const int strips = (camera.width + strip - 1) / strip;
  std::vector<std::uint64_t> steps(strips, 0), column_steps(strips, 0), culled(strips, 0), shown(strips, 0);
  std::optional<FramePace> pace;
  if (options.pace_ms && *options.pace_ms > 0 && !quality.reference) {
    pace.emplace(start, *options.pace_ms, strips, options.threads > 0 ? options.threads : pool_threads(),
                 *quality.tolerance);
    cx.pace = &*pace;
  }
  const bool cancellable = options.cancelled || options.deadline;
  std::atomic<int> stopped{0};  // 0: running, 1: cancelled, 2: deadline
  parallel_for(
      strips, options.threads,
      [&](int i) {
        if (cancellable) {  // checked at every strip boundary; a stopped render skips what is left
          bool by_deadline = false;
          if (stopped.load() || stop_requested(options, by_deadline)) {
            if (!stopped.load()) stopped.store(by_deadline ? 2 : 1);
            return;
          }
        }
        CancelScope scope(cancellable ? &options : nullptr);
        const int c0 = i * strip, c1 = std::min(camera.width, c0 + strip);
        StripWriter out(cx, result.image, depth, c0, c1);
        const StripSteps done = quality.reference ? reference_strip(cx, c0 * n, c1 * n, lipschitz, out)
                                                  : sweep_strip(cx, c0 * n, c1 * n, out);
        steps[i] = done.steps;
        culled[i] = done.culled;
        shown[i] = done.terrain_columns;
        column_steps[i] = quality.reference ? steps[i] : steps[i] * std::uint64_t(c1 - c0) * n;
        out.finish();
      },
      priority);
  if (stopped.load()) throw RenderCancelled(stopped.load() == 2);
  for (int i = 0; i < strips; ++i) {
    result.stats.depth_steps += steps[i];
    result.stats.column_steps += column_steps[i];
    result.stats.culled_steps += culled[i];
    result.stats.terrain_columns += shown[i];
  }
  result.stats.camera_below_terrain = quality.reference ? reference_camera_below(cx) : sweep_camera_below(cx);
  result.stats.tiles_used = pinned.tiles_pinned();
  if (pace) {  // every strip has ended (and reported)
    result.stats.tolerance_widest = pace->widest_tolerance();
    result.stats.tolerance_mean = pace->mean_tolerance();
  }
  result.stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<std::string> view_warnings(const RenderStats& stats) {
  std::vector<std::string> out;
  if (stats.camera_below_terrain) out.push_back(kWarnBelowTerrain);
  if (stats.terrain_columns == 0) out.push_back(kWarnNoTerrain);
  return out;
}

double curvature_per_cell2(const Scene& scene, const TerrainInfo& info) {
  if (!scene.curvature.value_or(info.georeferenced)) return 0;
  return info.cell_size_m * scene.vertical_exaggeration * (1 - scene.refraction) / (2 * scene.earth_radius_m);
}

double terrain_height_cells(const Terrain& terrain, double x, double y, double exaggeration) {
  const TerrainInfo& info = terrain.info();
  if (!std::isfinite(x) || !std::isfinite(y)) return NAN;
  if (info.periodic) {
    x = wrap_coordinate(x, info.width);
    y = wrap_coordinate(y, info.height);
  }
  if (info.nodata_is_sea) {
    // Nodata as sea packs to the sea code, which a real sample may hold too: the decoded tiles
    // tell them apart (exact() puts the point at the sea when a corner is nodata).
    Camera c;
    c.x = x;
    c.y = y;
    c.width = 1;
    c.height = 1;
    c.distance = 1;
    Quality q;
    q.lod_bias = -1e9;
    View view(c);
    PinnedView pinned(terrain, c, view, q, exaggeration, 1);
    pinned.pin_tiles();
    double z, rgb[3];
    return pinned.exact(x, y, z, rgb) ? z : NAN;
  }
  if (!info.periodic && (x < 0 || y < 0 || x >= info.width || y >= info.height)) return NAN;
  // The bilinear surface of PinnedView::exact() over level 0, read from the packed texels under
  // the default map (a view without a sea level): a dataset's texel store answers them, so a
  // fresh server's ground probe (alt_ref=agl) decodes no PNG. Their codes are the tiles' codes
  // as floats (exact), void nodata as kNoTerrainCode (no ground there).
  const TexelMap map = texel_map(info, std::nullopt, Scene{}.water);
  const double u = x - 0.5, v = y - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const std::int64_t i0 = std::int64_t(fu), j0 = std::int64_t(fv);
  const double ax = u - fu, ay = v - fv;
  auto index = [&](std::int64_t i, std::int64_t n) {
    return info.periodic ? int(((i % n) + n) % n) : int(std::clamp<std::int64_t>(i, 0, n - 1));
  };
  const int ts = info.tile_size;
  double code[4];
  for (int c = 0; c < 4; ++c) {
    const int i = index(i0 + (c & 1), info.width), j = index(j0 + (c >> 1), info.height);
    const auto tile = terrain.texels(0, i / ts, j / ts, map);
    const float k = tile->texel[std::size_t(j % ts) * std::size_t(tile->w) + std::size_t(i % ts)].code;
    if (k == kNoTerrainCode) return NAN;
    code[c] = k;
  }
  const double w[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
  const double z_scale = info.scale * exaggeration / info.cell_size_m;
  const double z_offset = info.offset * exaggeration / info.cell_size_m;
  return z_offset + z_scale * (w[0] * code[0] + w[1] * code[1] + w[2] * code[2] + w[3] * code[3]);
}

}  // namespace voxel
