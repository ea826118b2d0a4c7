#pragma once
// The camera contract of docs/design.md (pictures in docs/camera.md), as value types.
//
// World coordinates are map cells of level 0: sample (i, j) covers [i, i+1) x [j, j+1); x grows
// east (with the column), y grows south (with the row), z grows up, all in cells.
#include <cmath>
#include <cstdint>
#include <string>

namespace voxel {

// Its defaults are the defaults of every front end (voxel render, GET /v1/render and its OpenAPI
// document, flyover specs): they read Camera{} rather than repeat the numbers.
struct Camera {
  double x = 0, y = 0;            // position in cells; any finite value (periodic maps wrap it)
  double z = 0;                   // altitude in cells (callers convert from metres); any finite value
  double heading_deg = 0;         // clockwise from north (north is -y); any finite value
  double pitch_deg = 0;           // positive looks up; (-kMaxPitchDeg, kMaxPitchDeg)
  double fov_deg = 90;            // horizontal field of view; [kMinFovDeg, kMaxFovDeg]
  int width = 640, height = 480;  // output pixels; >= 1 each, width * height <= limits.max_pixels
  double distance = 1000;         // draw distance d_far in cells (depth along f); > 0
  double near = 0.05;             // d_near in cells; (0, distance]; clamped to distance when larger
};

// |pitch| < 90 degrees: at 90 the horizon row tan(pitch) is infinite.
inline constexpr double kMaxPitchDeg = 90.0;

// The field of view the contract renders: below 0.1 degrees the focal length (W/2)/tan(fov/2)
// reaches ~1e7 pixels and the horizon row of a steep pitch leaves the int range; above 179
// degrees the edge columns' ray slopes (tan(fov/2) > 115) put samples beyond the fixed-point
// range. Outside [kMinFovDeg, kMaxFovDeg] validate() refuses the camera (Error "camera.fov_deg").
inline constexpr double kMinFovDeg = 0.1;
inline constexpr double kMaxFovDeg = 179.0;

struct CameraLimits {
  std::int64_t max_pixels = std::int64_t(8192) * 8192;
  int max_side = 16384;
  double max_distance = 1e7;  // cells
};

// The one check of a camera: throws voxel::Error naming the first bad field by its name here,
// prefixed "camera." ("camera.fov_deg", "camera.z", "camera.width", ...); front ends map the name
// to their own parameter (render_error_fields() in render.hpp lists every name).
void validate(const Camera& camera, const CameraLimits& limits = {});

// The same image from a position near the map: periodic maps wrap x, y into [0, W) x [0, H)
// (exact); on a non-periodic map a camera farther off the map along x or y than every sample it
// can see (distance / cos(fov / 2) + 2 cells) sees only sky, so that coordinate is clamped to
// that reach (it still sees only sky). Keeps every position the renderer handles within
// +-(map side + 1.2e9) cells, inside the fixed-point range. `camera` must have passed validate().
Camera reduce_position(Camera camera, int map_width, int map_height, bool periodic);

// Quantities derived from a camera, exactly as the contract writes them.
struct View {
  double fx, fy;   // forward f = (sin psi, -cos psi)
  double rx, ry;   // right   r = (cos psi,  sin psi)
  double focal;    // F = (Wi / 2) / tan(phi / 2), pixels
  double horizon;  // y_h = Hi / 2 + F * tan(theta), rows from the top

  explicit View(const Camera& c);
  // u for a column position given in pixels from the left edge (column c's centre is c + 0.5).
  double u_at(double column_x, int width) const { return (column_x - 0.5 * width) / focal; }
  // Slope of the ray through a row position (row r's centre is r + 0.5): z rises by slope * d.
  double slope_at(double row_y) const { return (horizon - row_y) / focal; }
  // Screen row of a terrain point of height z at depth d.
  double row_of(double z, double z_cam, double d) const { return horizon - focal * (z - z_cam) / d; }
};

// Where a world point (cells) appears: the inverse of the ground line P(d) = (x, y) + d (f + u r)
// and of row(z, d). column and row are image positions in pixels (column c's centre is c + 0.5),
// depth is d along f; depth <= 0: the point is not in front of the camera (column and row NaN).
// Curvature is the caller's: pass z already dropped by kappa s^2.
struct ScreenPoint {
  double column, row, depth;
};
ScreenPoint project_point(const Camera& camera, const View& view, double x, double y, double z);

// Reduces a coordinate into [0, period) exactly (fmod is exact in binary floating point).
inline double wrap_coordinate(double v, double period) {
  double w = std::fmod(v, period);
  if (w < 0) w += period;
  if (w >= period) w = 0;  // -tiny + period rounds to period
  return w;
}

}  // namespace voxel
