// The subjects the renderer's checks name (render.hpp): camera.cpp validate(), render.cpp
// validate_scene() and render()'s quality checks, and quality_preset().
#include "voxel/render/render.hpp"

namespace voxel {

const std::vector<std::string>& render_error_fields() {
  static const std::vector<std::string> fields = {
      "camera.x", "camera.y", "camera.z", "camera.heading_deg", "camera.pitch_deg", "camera.fov_deg", "camera.distance",
      "camera.near", "camera.width", "camera.height", "scene.fog_distance", "scene.sea_level", "scene.refraction",
      "scene.earth_radius_m", "scene.vertical_exaggeration",
      // The preset name (quality_preset) and a custom Quality's knobs (render()).
      "quality", "quality.supersample", "quality.step_min", "quality.step_increment", "quality.step_growth",
      "quality.span_shift"};
  return fields;
}

}  // namespace voxel
