#pragma once
// Dataset.render()'s keywords -> the CLI's view flags (app/commands.hpp's ViewFlags), each value
// checked through its row of the parameter table (voxel/render/params.hpp) as GET /v1/render
// checks it, so that the three front ends take the same names, domains and defaults.
#include <pybind11/pybind11.h>

#include <string>

#include "commands.hpp"

namespace voxel::python {

struct RenderCall {
  ViewFlags flags;     // as `voxel render` would have parsed them
  bool depth = false;  // depth=True: the image carries a depth array
};

// Throws ValueError naming the keyword for a bad value, TypeError for an unknown keyword.
RenderCall render_call(const pybind11::kwargs& kwargs);

// The keywords render() takes, with units, defaults and descriptions from the table (its docstring).
std::string render_keywords_doc();

}  // namespace voxel::python
