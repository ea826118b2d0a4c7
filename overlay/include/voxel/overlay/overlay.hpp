#pragma once
// Map furniture drawn over a finished render (issue 29): labels at terrain points with a leader
// line, a north arrow, a scale bar and a title. Below app/, server/ and flyover/, above the
// renderer; no GDAL here: the front ends turn latitude/longitude into cells and give the grid
// convergence (voxel/ingest/georef.hpp). Geometry (where things go) is separate from drawing, so
// tests compare positions and lengths, not images. docs/api.md, "Overlays".
#include <optional>
#include <string>
#include <vector>

#include "voxel/core/image.hpp"
#include "voxel/render/camera.hpp"
#include "voxel/render/render.hpp"

namespace voxel::overlay {

// The Debian path of fonts-dejavu-core's sans face: the default of --font and overlay.font.
inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct Label {
  std::string text;     // checked by the parameter table's text rule (label_text.hpp)
  double x = 0, y = 0;  // level-0 cells; the point sits on the terrain surface there
};

struct Spec {
  std::vector<Label> labels;
  bool north_arrow = false;
  bool scale_bar = false;
  std::string title;  // empty: none
  // Grid convergence at the camera, degrees (GeoRef::convergence_deg): true north is this many
  // degrees anticlockwise of grid north (-y). 0 for ungeoreferenced maps (the arrow: grid north).
  double convergence_deg = 0;
  std::string font = kDefaultFont;
  bool any() const { return !labels.empty() || north_arrow || scale_bar || !title.empty(); }
};

struct PlacedLabel {
  std::string text;
  double column = 0, row = 0, depth = 0;  // the point's projection (ScreenPoint)
  bool in_view = false;                   // in front of the camera, within the image and the draw distance
  bool visible = false;                   // in view and not occluded (the depth buffer decides)
};

struct ScaleBar {
  double metres = 0;            // a round length: 1, 2 or 5 x 10^k metres
  double pixels = 0;            // its length on the image at the centre depth, unrounded
  double metres_per_pixel = 0;  // at the centre pixel's depth
};

struct Geometry {
  std::vector<PlacedLabel> labels;
  std::optional<ScaleBar> scale_bar;  // unset when not asked or the image's centre is sky
  std::optional<double> north_deg;    // the arrow, degrees clockwise from the image's up
  std::vector<std::string> warnings;  // what was asked and could not be drawn ("scale bar: ...")
};

// Where everything goes. `depth` is the render's depth buffer (RenderOptions::want_depth) of
// `camera`; label heights are the terrain's exact surface (terrain_height_cells) dropped by the
// scene's curvature, as the renderer draws it.
Geometry layout(const Terrain& terrain, const Camera& camera, const Scene& scene, const DepthImage& depth,
                const Spec& spec);

// Draws `geometry` into `image` (the render of the same camera) with FreeType. Throws Error naming
// the font file when it is missing or unreadable.
void draw(Image& image, const Geometry& geometry, const Spec& spec);

// Throws Error naming the font file when FreeType cannot open it (front ends check before work).
void check_font(const std::string& path);

// The two at once: layout, then draw; returns the geometry.
Geometry apply(Image& image, const Terrain& terrain, const Camera& camera, const Scene& scene, const DepthImage& depth,
               const Spec& spec);

// A round length for a scale bar: the largest 1, 2 or 5 x 10^k metres that is at most
// `max_metres` (> 0).
double round_length(double max_metres);

}  // namespace voxel::overlay
