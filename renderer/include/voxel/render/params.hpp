#pragma once
// The one table of camera and scene parameters, below every front end that reads them: what each
// is called in GET /v1/render (and the viewer URL), in `voxel render` and in a flyover spec, its
// renderer field, and its domain as data (type, unit, ends open or closed, choices, default).
// The server's query parser, the CLI's flags and the flyover spec parser check values through it
// (domain_error, choice_error); validate() and validate_scene() check the renderer's fields with
// the same rows; the OpenAPI document and docs/api.md's table are generated from it (checked by
// tests/server/camera_params_test.cpp), and tests/server/param_domains_test.cpp proves the three
// parsers accept and refuse the same values for every row.
//
// The renderer names its own fields in errors ("camera.fov_deg"); a front end names the
// parameter through this table (names_of_field).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "voxel/render/camera.hpp"

namespace voxel {

struct RenderParam {
  std::string name;   // query parameter (and viewer URL key)
  std::string field;  // the renderer's field it sets ("camera.fov_deg", "scene.fog_distance"), or ""
  std::string type;   // OpenAPI type: number, integer, string
  std::string unit;   // "cells", "metres", "degrees", "pixels", "" (none)
  // The domain of a number: every value finite, within the ends given (absent: unbounded).
  std::optional<double> minimum, maximum;
  bool exclusive_minimum = false, exclusive_maximum = false;
  nlohmann::json default_value;     // null: no default (required, or absent means "none")
  std::vector<std::string> values;  // the choices of a string, when it is one
  std::string pattern;              // the form of a free string ("^#?[0-9A-Fa-f]{6}$": a colour)
  std::string flag;                 // voxel render
  std::string spec;                 // flyover spec field
  std::string description;
  bool required = false;
  // Free texts (overlay labels, title, the font's path): at most max_length code points of UTF-8
  // without control characters (text_error); a repeatable parameter at most max_count times. 0: no
  // such rule.
  int max_length = 0;
  int max_count = 0;
  // false: not a GET /v1/render parameter (the font: a client names no file of the server's; the
  // server draws in its output.font). Such a row is absent from the OpenAPI document.
  bool http = true;
};

// Every row, with the limits that depend on the front end filled in: width up to max_width, ...
// (the server's config; CameraLimits{} for `voxel render` and specs).
std::vector<RenderParam> render_params(int max_width, int max_height, double max_distance);
// The rows under CameraLimits{} (built once).
const std::vector<RenderParam>& render_params();
// The row called `name` ("fov") under CameraLimits{}; throws std::logic_error for a name no row has.
const RenderParam& render_param(const std::string& name);

// Why `v` is outside the row's domain ("200 is outside [-180, 180] degrees", "nan is not a finite
// number", "1.5 is not a whole number"), or nullopt when it is inside. Callers prefix their name.
std::optional<std::string> domain_error(const RenderParam& p, double v);
// A number's text as every front end reads it (HTTP query values, CLI flags): decimal or
// exponent form with at most one sign and nothing around it (no space, no NUL, no "+-5").
// nullopt with `error` set ("is not a number", "is not a finite number") otherwise.
std::optional<double> number_from_text(const std::string& text, std::string& error);
// Why `text` is not one of the row's choices ("\"sea\" is not msl or agl"), or nullopt.
std::optional<std::string> choice_error(const RenderParam& p, const std::string& text);

// Why `text` breaks the row's text rule (not UTF-8, a control character, longer than max_length
// code points, empty), or nullopt. For rows with max_length.
std::optional<std::string> text_error(const RenderParam& p, const std::string& text);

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

}  // namespace voxel
