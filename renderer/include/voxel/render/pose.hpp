#pragma once
// A still's pose: everything needed to render it again, as one JSON value (docs/api.md "Stills
// carry their pose"). Every PNG the CLI and the server write for a view carries it (codec's
// metadata.hpp: iTXt "voxel:pose"; JPEG and WebP: XMP), `voxel render --pose-out` writes it and
// `voxel render --camera STILL` reads it back. Its `camera` object is a camera file (keys as the
// flags), so the same reader takes either:
//   {"voxel": "0.1.0",
//    "dataset": {"name": "rmnp", "version": "..."},
//    "camera": {"x", "y" (cells), "z" (cells, exact), "alt" (metres above the datum: z in metres),
//               "heading" (grid degrees), "pitch", "fov", "width", "height", "distance"},
//    "scene": {"exaggeration", "refraction", "water" (RRGGBB), and when set "sky" (RRGGBB),
//              "fog" (cells), "sea_level" (metres), "curvature" ("on"/"off")},
//    "quality": {"name", and when set "tolerance"}}
// Numbers are written in their shortest form that reads back to the same double.
#include <string>

#include <nlohmann/json.hpp>

#include "voxel/render/camera.hpp"
#include "voxel/render/quality.hpp"
#include "voxel/render/render.hpp"
#include "voxel/render/terrain.hpp"

namespace voxel {

// `dataset` is the name the caller opened it by (the server's catalog name, the CLI's folder).
nlohmann::json pose_json(const std::string& dataset, const TerrainInfo& info, const Camera& camera, const Scene& scene,
                         const Quality& quality);
// The same with the dataset's version and the camera's altitude in metres given (flyover frames).
nlohmann::json pose_json(const std::string& dataset, const std::string& version, double alt_m, const Camera& camera,
                         const Scene& scene, const Quality& quality);

// Whether `j` is a pose (an object with "voxel" and a "camera" object) rather than a camera file.
bool is_pose(const nlohmann::json& j);

}  // namespace voxel
