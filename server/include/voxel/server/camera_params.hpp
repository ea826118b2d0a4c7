#pragma once
// The one table of camera and scene parameters: what each is called in GET /v1/render (and the
// viewer URL, which uses the same names), in `voxel render`, and in a flyover spec, with its
// unit, domain and default, and the renderer field it sets. The OpenAPI document is generated from
// it and docs/api.md's table is checked against that document by a test
// (tests/server/test_camera_params.cpp). The renderer names its own fields in errors
// ("camera.fov_deg"); the server and `voxel render` name the parameter through this table.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace voxel::server {

struct CameraParam {
  std::string name;   // query parameter (and viewer URL key)
  std::string field;  // the renderer's field it sets ("camera.fov_deg", "scene.fog_distance"), or ""
  std::string type;   // OpenAPI type: number, integer, string
  std::string unit;   // "cells", "metres", "degrees", "pixels", "" (none)
  std::optional<double> minimum, maximum;
  bool exclusive_minimum = false, exclusive_maximum = false;
  nlohmann::json default_value;     // null: no default (required, or absent means "none")
  std::vector<std::string> values;  // enum, when a choice
  std::string flag;                 // voxel render
  std::string spec;                 // flyover spec field
  std::string description;
  bool required = false;
};

// Limits that depend on the server's config (width up to limits.max_width, ...) are filled in.
std::vector<CameraParam> camera_params(int max_width, int max_height, double max_distance);

// The parameter and the flag that set a renderer field (render_error_fields() in
// voxel/render/render.hpp): "camera.fov_deg" -> {"fov", "--fov"}. nullopt when none does.
struct FieldNames {
  std::string param, flag;
};
std::optional<FieldNames> names_of_field(const std::string& field);

// The renderer fields no parameter sets (the front ends fill them: camera.near keeps its default,
// scene.earth_radius_m comes from the dataset's ellipsoid, supersample from the preset): an
// error naming one is the program's fault, not the request's.
bool internal_field(const std::string& field);

}  // namespace voxel::server
