// Where the overlays go (overlay.hpp): labels at their points' projection (project_point, the
// camera contract), the scale bar from the centre pixel's depth, the arrow from the heading.
#include <algorithm>
#include <cmath>

#include "voxel/core/angles.hpp"
#include "voxel/overlay/overlay.hpp"

namespace voxel::overlay {
namespace {

// A label's point is visible when some pixel within kSearchPx of its projection has a depth at
// least its own, less a slack: the sweep's depths step with the schedule (a few % of d far away)
// and a point on a summit shares its pixel with the summit's own slopes.
constexpr int kSearchPx = 1;
constexpr double kDepthSlackFraction = 0.05, kDepthSlackCells = 2.0;

bool depth_reaches(const DepthImage& depth, double column, double row, double d) {
  const int c0 = int(std::floor(column)), r0 = int(std::floor(row));
  const double need = d * (1 - kDepthSlackFraction) - kDepthSlackCells;
  for (int r = r0 - kSearchPx; r <= r0 + kSearchPx; ++r)
    for (int c = c0 - kSearchPx; c <= c0 + kSearchPx; ++c) {
      if (c < 0 || r < 0 || c >= depth.width || r >= depth.height) continue;
      if (!(depth.at(c, r) < need)) return true;  // farther, or sky (infinite)
    }
  return false;
}

}  // namespace

double round_length(double max_metres) {
  double p = std::pow(10.0, std::floor(std::log10(max_metres)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= max_metres * (1 + 1e-12)) return m * p;
  return p / 2;  // log10 rounding put p a decade high
}

Geometry layout(const Terrain& terrain, const Camera& camera, const Scene& scene, const DepthImage& depth,
                const Spec& spec) {
  Geometry g;
  const View view(camera);
  const TerrainInfo& info = terrain.info();
  const double kappa = curvature_per_cell2(scene, info);
  for (const Label& l : spec.labels) {
    PlacedLabel p;
    p.text = l.text;
    const double z = terrain_height_cells(terrain, l.x, l.y, scene.vertical_exaggeration);
    const double s2 = (l.x - camera.x) * (l.x - camera.x) + (l.y - camera.y) * (l.y - camera.y);
    const ScreenPoint sp = project_point(camera, view, l.x, l.y, z - kappa * s2);
    p.column = sp.column;
    p.row = sp.row;
    p.depth = sp.depth;
    p.in_view = std::isfinite(z) && sp.depth > 0 && sp.depth <= camera.distance && sp.column >= 0 &&
                sp.column < camera.width && sp.row >= 0 && sp.row < camera.height;
    p.visible = p.in_view && depth_reaches(depth, sp.column, sp.row, sp.depth);
    g.labels.push_back(std::move(p));
  }
  if (spec.scale_bar) {
    const int c = camera.width / 2, r = camera.height / 2;
    const double d = depth.width > c && depth.height > r ? depth.at(c, r) : INFINITY;
    if (std::isfinite(d) && d > 0) {
      // A segment across the view at depth d: one pixel spans d / F cells (P(d)'s step per column).
      ScaleBar b;
      b.metres_per_pixel = d / view.focal * info.cell_size_m;
      b.metres = round_length(b.metres_per_pixel * camera.width / 4);  // at most a quarter of the width
      b.pixels = b.metres / b.metres_per_pixel;
      g.scale_bar = b;
    } else {
      g.warnings.push_back("scale bar: the image's centre shows no terrain");
    }
  }
  if (spec.north_arrow) {
    // Seen from above with the view direction up: true north lies at -(true heading), and the
    // true heading is the grid heading plus the convergence.
    double a = -(camera.heading_deg + spec.convergence_deg);
    a = std::fmod(a, 360.0);
    if (a <= -180) a += 360;
    if (a > 180) a -= 360;
    g.north_deg = a;
  }
  return g;
}

Geometry apply(Image& image, const Terrain& terrain, const Camera& camera, const Scene& scene, const DepthImage& depth,
               const Spec& spec) {
  Geometry g = layout(terrain, camera, scene, depth, spec);
  draw(image, g, spec);
  return g;
}

}  // namespace voxel::overlay
