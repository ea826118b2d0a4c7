#include "voxel/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include "voxel/core/angles.hpp"
#include "voxel/core/error.hpp"
#include "voxel/core/image.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/params.hpp"

namespace voxel {

namespace {

void require_finite(double v, const char* name) {
  if (!std::isfinite(v)) throw Error(name, number_text(v) + " is not a finite number");
}
}  // namespace

DepthImage::DepthImage(int w, int h) : width(w), height(h), depth(std::size_t(w) * std::size_t(h), INFINITY) {}

void validate(const Camera& c, const CameraLimits& limits) {
  require_finite(c.x, "camera.x");
  require_finite(c.y, "camera.y");
  require_finite(c.z, "camera.z");
  require_finite(c.heading_deg, "camera.heading_deg");
  require_finite(c.pitch_deg, "camera.pitch_deg");
  require_finite(c.fov_deg, "camera.fov_deg");
  require_finite(c.distance, "camera.distance");
  require_finite(c.near, "camera.near");
  // pitch and fov: the domains of the parameter table (params.cpp), the one statement of them.
  if (auto e = domain_error(render_param("pitch"), c.pitch_deg)) throw Error("camera.pitch_deg", *e);
  if (auto e = domain_error(render_param("fov"), c.fov_deg)) throw Error("camera.fov_deg", *e);
  if (!(c.distance > 0)) throw Error("camera.distance", number_text(c.distance) + " must be > 0 cells");
  if (c.distance > limits.max_distance)
    throw Error("camera.distance",
                number_text(c.distance) + " is over the limit of " + number_text(limits.max_distance) + " cells");
  if (!(c.near > 0)) throw Error("camera.near", number_text(c.near) + " must be > 0 cells");
  if (c.width < 1 || c.width > limits.max_side)
    throw Error("camera.width", std::to_string(c.width) + " is outside [1, " + std::to_string(limits.max_side) + "]");
  if (c.height < 1 || c.height > limits.max_side)
    throw Error("camera.height", std::to_string(c.height) + " is outside [1, " + std::to_string(limits.max_side) + "]");
  if (std::int64_t(c.width) * c.height > limits.max_pixels)
    throw Error("camera.width", std::to_string(c.width) + "x" + std::to_string(c.height) + " is over the limit of " +
                                    std::to_string(limits.max_pixels) + " pixels");
}

Camera reduce_position(Camera c, int map_width, int map_height, bool periodic) {
  if (periodic) {
    c.x = wrap_coordinate(c.x, map_width);
    c.y = wrap_coordinate(c.y, map_height);
    return c;
  }
  // Every visible sample lies within distance / cos(fov / 2) of the camera (depth <= distance,
  // lateral offset <= depth * tan(fov / 2)).
  const double reach = c.distance / std::cos(radians(c.fov_deg) / 2) + 2;
  c.x = std::clamp(c.x, -reach, map_width + reach);
  c.y = std::clamp(c.y, -reach, map_height + reach);
  return c;
}

View::View(const Camera& c) {
  // Reduced into [0, 360) first (exactly), so that 0, 360 and -720 give bit-identical images.
  const double psi = radians(wrap_coordinate(c.heading_deg, 360.0));
  fx = std::sin(psi);
  fy = -std::cos(psi);
  rx = std::cos(psi);
  ry = std::sin(psi);
  focal = (c.width / 2.0) / std::tan(radians(c.fov_deg) / 2.0);
  horizon = c.height / 2.0 + focal * std::tan(radians(c.pitch_deg));
}

ScreenPoint project_point(const Camera& camera, const View& view, double x, double y, double z) {
  const double dx = x - camera.x, dy = y - camera.y;
  const double d = dx * view.fx + dy * view.fy;
  if (!(d > 0)) return {std::nan(""), std::nan(""), d};
  const double u = (dx * view.rx + dy * view.ry) / d;  // P(d) - (x, y) = d (f + u r)
  return {0.5 * camera.width + u * view.focal, view.row_of(z, camera.z, d), d};
}

}  // namespace voxel
