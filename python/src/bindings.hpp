#pragma once
// The parts of the Python module `voxel` (module.cpp puts them together) and how they report a
// voxel::Error: the library names its own fields and the CLI's flags; Python names keywords.
#include <pybind11/pybind11.h>

#include <string>

#include "voxel/core/error.hpp"

namespace voxel::python {

namespace py = pybind11;

void bind_image(py::module_& m);    // voxel.Image, voxel.read_png
void bind_dataset(py::module_& m);  // voxel.Dataset, voxel.open
void bind_ingest(py::module_& m);   // voxel.ingest

// The keyword an error's subject means: a renderer field ("camera.fov_deg") or a CLI flag
// ("--fov", "--alt-ref") through the parameter table; "" when it is neither (a file path).
std::string keyword_of_subject(const std::string& subject);
// ValueError "KEYWORD: message" for an error about a keyword, else with e.what().
py::value_error value_error(const Error& e);

}  // namespace voxel::python
