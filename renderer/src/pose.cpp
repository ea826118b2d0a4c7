// A still's pose as JSON (see pose.hpp).
#include "voxel/render/pose.hpp"

#include "voxel/core/rgb_hex.hpp"

namespace voxel {

nlohmann::json pose_json(const std::string& dataset, const TerrainInfo& info, const Camera& camera, const Scene& scene,
                         const Quality& quality) {
  // The inverse of metres_to_cells.
  return pose_json(dataset, info.version, camera.z * info.cell_size_m / scene.vertical_exaggeration, camera, scene,
                   quality);
}

nlohmann::json pose_json(const std::string& dataset, const std::string& version, double alt_m, const Camera& camera,
                         const Scene& scene, const Quality& quality) {
  const double ex = scene.vertical_exaggeration;
  nlohmann::json cam = {{"x", camera.x},
                        {"y", camera.y},
                        {"z", camera.z},
                        {"alt", alt_m},
                        {"heading", camera.heading_deg},
                        {"pitch", camera.pitch_deg},
                        {"fov", camera.fov_deg},
                        {"width", camera.width},
                        {"height", camera.height},
                        {"distance", camera.distance}};
  nlohmann::json sc = {{"exaggeration", ex}, {"refraction", scene.refraction}, {"water", rgb_hex(scene.water)}};
  if (scene.sky_flat) sc["sky"] = rgb_hex(*scene.sky_flat);
  if (scene.fog_distance) sc["fog"] = *scene.fog_distance;
  if (scene.sea_level) sc["sea_level"] = *scene.sea_level;
  if (scene.curvature) sc["curvature"] = *scene.curvature ? "on" : "off";
  nlohmann::json q = {{"name", quality.name}};
  if (quality.tolerance) q["tolerance"] = *quality.tolerance;
  return {{"voxel", VOXEL_VERSION},
          {"dataset", {{"name", dataset}, {"version", version}}},
          {"camera", cam},
          {"scene", sc},
          {"quality", q}};
}

bool is_pose(const nlohmann::json& j) {
  return j.is_object() && j.contains("voxel") && j.contains("camera") && j["camera"].is_object();
}

}  // namespace voxel
