#pragma once
// GET /v1/render parameters, parsed once into typed values and checked once (the parameter table,
// voxel/render/params.hpp, and the renderer's validate()) against the server limits, before any
// dataset is touched. Cell mode: x, y in map cells, heading from grid north. Geographic mode: lat, lon
// (WGS 84 degrees), heading from true north. alt is metres in both, above mean sea level (the
// dataset's vertical datum) or above the ground under the camera (alt_ref=agl).
#include <optional>
#include <string>

#include "overlay_request.hpp"
#include "query.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/config/config.hpp"
#include "voxel/core/image.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/render.hpp"

namespace voxel::server {

struct RenderRequest {
  std::string dataset;
  bool geographic = false;
  double x = 0, y = 0;      // cells (cell mode)
  double lat = 0, lon = 0;  // degrees (geographic mode)
  double alt_m = 0;
  bool alt_agl = false;
  // The dataset's suggested camera (voxel/render/suggested_camera.hpp) where the query gives none:
  // no x/y/lat/lon: its position, and its heading, pitch and distance unless given; no alt: its
  // altitude (msl).
  bool suggested_position = false, suggested_alt = false;
  bool has_heading = false, has_pitch = false, has_distance = false;
  // Unset parameters keep the renderer's defaults (Camera{}, Scene{}), as `voxel render` does.
  double heading = Camera{}.heading_deg, pitch = Camera{}.pitch_deg;  // degrees
  double fov = Camera{}.fov_deg, distance = Camera{}.distance;        // degrees, cells
  int width = Camera{}.width, height = Camera{}.height;
  Quality quality = quality_preset("balanced");  // the preset named by `quality`
  bool has_quality = false;                      // `quality` given: a budget keeps that preset
  // budget_ms: the render time to aim at; the route sets quality.tolerance from the cost model
  // before the ETag (the tag names the tolerance chosen, not the budget). Not with tolerance.
  std::optional<double> budget_ms;
  std::optional<Rgb> sky;
  std::optional<double> fog;                            // cells
  bool depth = false;                                   // format=depth
  double exaggeration = Scene{}.vertical_exaggeration;  // (0, 1000]: z = metres * exaggeration / cell_size_m
  // Issue 10: sea level (metres), water colour, curvature (unset: the dataset's default), K.
  std::optional<double> sea_level;
  Rgb water = Scene{}.water;
  std::optional<bool> curvature;
  double refraction = Scene{}.refraction;

  // look_at_x/look_at_y (cells) or look_at_lat/look_at_lon (degrees), look_at_alt (metres above
  // the datum; default: the ground there): heading and pitch are computed to look at that point.
  struct LookAt {
    bool geographic = false;
    double x = 0, y = 0, lat = 0, lon = 0;
    std::optional<double> alt_m;
  };
  std::optional<LookAt> look_at;
  // format=png|jpeg|webp; unset with depth (format=depth) and when not given (Accept decides).
  std::optional<codec::ImageFormat> format;
  std::optional<int> image_quality;  // JPEG/WebP quality 1..100 (`jpeg_quality`)
  OverlayRequest overlays;           // issue 29: labels, north arrow, scale bar, title

  // Every effective value (`format` as negotiated: set it before calling, unless depth) in a fixed order with exact
  // number formatting: equal requests (however their query strings were ordered or spelled) give equal strings. The
  // ETag hashes it.
  std::string canonical() const;
};

// Throws HttpError: 400 naming the parameter for bad values, 413 for a request over a limit.
// Camera and scene values are checked by the renderer's own validate()/validate_scene().
RenderRequest parse_render_request(QueryReader& query, const ServerLimits& limits);

// The renderer's camera limits under the server's config (limits.max_pixels, ...).
CameraLimits camera_limits(const ServerLimits& limits);

}  // namespace voxel::server
