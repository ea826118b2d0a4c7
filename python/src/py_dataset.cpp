// voxel.open(DIR) -> Dataset; Dataset.render(**keywords) -> Image. A render runs as `voxel render`
// runs it (cli_render.cpp: the same ViewFlags, checks and renderer call), without the GIL, so
// Python threads render at once.
#include <pybind11/stl.h>

#include <chrono>
#include <filesystem>

#include "bindings.hpp"
#include "py_image.hpp"
#include "render_kwargs.hpp"
#include "voxel/ingest/georef.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/pose.hpp"
#include "voxel/render/render.hpp"

namespace voxel::python {

namespace {

struct PyDataset {
  std::string path;
  Manifest manifest;
  std::optional<GeoRef> geo;
  std::shared_ptr<Terrain> terrain;
};

// One tile cache for every dataset the process opens, of the CLI's size (camera_flags.cpp).
std::shared_ptr<TileCache> tile_cache() {
  static const auto cache = std::make_shared<TileCache>(std::uint64_t(1) << 30);
  return cache;
}

PyDataset open(const std::string& path) {
  try {
    py::gil_scoped_release release;
    PyDataset ds{path, read_manifest(path), std::nullopt, open_dataset(path, tile_cache())};
    ds.geo = GeoRef::from_manifest(ds.manifest);
    return ds;
  } catch (const Error& e) {
    throw py::value_error(e.what());  // the file and the key (manifest.json: ...)
  }
}

double seconds(std::chrono::steady_clock::time_point t) {  // time.monotonic()'s clock on Linux
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

PyImage render_view(const PyDataset& ds, const py::kwargs& kwargs) {
  RenderCall call = render_call(kwargs);
  call.flags.dataset = ds.path;
  const ViewFlags& flags = call.flags;
  Camera camera;
  Scene scene;
  Quality quality;
  try {  // the input, in cli_render.cpp's order; errors name the keyword
    py::gil_scoped_release release;
    quality = flags.quality_choice();
    scene = flags.scene();
    camera = flags.camera(*ds.terrain);
    validate(camera);
    validate_scene(scene);
  } catch (const Error& e) {
    throw value_error(e);
  }
  PyImage out;
  try {  // the work: a failure here is not the caller's input (the CLI's exit 1)
    py::gil_scoped_release release;
    RenderOptions options;
    options.threads = flags.threads;
    options.want_depth = call.depth;
    const auto started = std::chrono::steady_clock::now();
    RenderOutput result = render(*ds.terrain, camera, scene, quality, options);
    const auto finished = std::chrono::steady_clock::now();
    out.image = std::move(result.image);
    out.pose = pose_json(ds.path, ds.terrain->info(), camera, scene, quality).dump();
    if (call.depth) out.depth = std::move(result.depth);
    out.stats = {{"ms", result.stats.ms},
                 {"tiles_used", result.stats.tiles_used},
                 {"warnings", view_warnings(result.stats)},
                 {"quality", quality.name},
                 {"camera",
                  {{"x", camera.x},
                   {"y", camera.y},
                   {"z", camera.z},
                   {"heading", camera.heading_deg},
                   {"pitch", camera.pitch_deg}}},
                 {"started", seconds(started)},
                 {"finished", seconds(finished)}};
  } catch (const Error& e) {
    throw std::runtime_error(e.what());
  }
  return out;
}

py::object json_value(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// (min x, min y, max x, max y) of the level-0 grid in the dataset's CRS, from its geotransform.
py::object bounds(const PyDataset& ds) {
  const auto gt = ds.manifest.extra.find("geotransform");
  if (gt == ds.manifest.extra.end() || !gt->is_array() || gt->size() != 6) return py::none();
  const auto t = gt->get<std::vector<double>>();
  const double xs[] = {t[0], t[0] + t[1] * ds.manifest.width + t[2] * ds.manifest.height};
  const double ys[] = {t[3], t[3] + t[4] * ds.manifest.width + t[5] * ds.manifest.height};
  return py::make_tuple(std::min(xs[0], xs[1]), std::min(ys[0], ys[1]), std::max(xs[0], xs[1]), std::max(ys[0], ys[1]));
}

// (west, south, east, north) in WGS 84 degrees over the grid's corners and edge midpoints.
py::object lonlat_bounds(const PyDataset& ds) {
  if (!ds.geo) return py::none();
  double w = 180, s = 90, e = -180, n = -90;
  const double W = ds.manifest.width, H = ds.manifest.height;
  for (double fx : {0.0, 0.5, 1.0})
    for (double fy : {0.0, 0.5, 1.0}) {
      const auto ll = ds.geo->cells_to_lonlat(fx * W, fy * H);
      w = std::min(w, ll[0]), e = std::max(e, ll[0]), s = std::min(s, ll[1]), n = std::max(n, ll[1]);
    }
  return py::make_tuple(w, s, e, n);
}

}  // namespace

void bind_dataset(py::module_& m) {
  static const std::string render_doc = render_keywords_doc();  // lives as long as the module: passed by pointer
  py::class_<PyDataset>(m, "Dataset", "A dataset folder (manifest.json + tiles), opened by voxel.open(DIR).")
      .def_readonly("path", &PyDataset::path)
      .def_property_readonly("name", [](const PyDataset& d) { return d.terrain->info().name; })
      .def_property_readonly(
          "manifest", [](const PyDataset& d) { return json_value(d.manifest.to_json()); }, "manifest.json as a dict")
      .def_property_readonly(
          "width", [](const PyDataset& d) { return d.manifest.width; }, "level-0 cells, x")
      .def_property_readonly(
          "height", [](const PyDataset& d) { return d.manifest.height; }, "level-0 cells, y")
      .def_property_readonly("levels", [](const PyDataset& d) { return d.manifest.levels; })
      .def_property_readonly("tile_size", [](const PyDataset& d) { return d.manifest.tile_size; })
      .def_property_readonly(
          "cell_size_m",
          [](const PyDataset& d) { return py::make_tuple(d.manifest.cell_size_m[0], d.manifest.cell_size_m[1]); })
      .def_property_readonly(
          "height_range_m", [](const PyDataset& d) { return py::make_tuple(d.manifest.min_m, d.manifest.max_m); },
          "(lowest, highest) terrain in metres")
      .def_property_readonly("georeferenced", [](const PyDataset& d) { return d.geo.has_value(); })
      .def_property_readonly("epsg",
                             [](const PyDataset& d) -> py::object {
                               return d.geo && d.geo->epsg() ? py::cast(d.geo->epsg()) : py::none();
                             })
      .def_property_readonly("bounds", &bounds, "(min x, min y, max x, max y) in the dataset's CRS, or None")
      .def_property_readonly("lonlat_bounds", &lonlat_bounds, "(west, south, east, north) in WGS 84 degrees, or None")
      .def("render", &render_view, render_doc.c_str())
      .def("__repr__", [](const PyDataset& d) {
        return "<voxel.Dataset '" + d.path + "' " + std::to_string(d.manifest.width) + "x" +
               std::to_string(d.manifest.height) + ">";
      });
  m.def("open", &open, py::arg("path"), "Open a dataset folder (what `voxel ingest --out` wrote).");
}

}  // namespace voxel::python
