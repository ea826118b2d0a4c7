// render()'s keywords, by the parameter table's names (x, alt_ref, look_at_x, sea_level...), plus
// camera (a JSON camera file, as --camera), threads (as --threads) and depth.
#include "render_kwargs.hpp"

#include <algorithm>
#include <iterator>

#include "voxel/core/number_text.hpp"
#include "voxel/render/params.hpp"

namespace voxel::python {

namespace py = pybind11;

namespace {

// The table's rows render() sets, each a field of ViewFlags below. The others are refused by name
// (TypeError), never taken and dropped: the encoder's jpeg_quality (Image.save's), the overlays
// (label, north_arrow, scale_bar, title, font: render() draws none) and budget_ms (a one-shot call
// has no cost model), until render() sets them.
constexpr const char* kTextRows[] = {"quality", "alt_ref", "sky", "water", "curvature"};
constexpr const char* kNumberRows[] = {"width",        "height",    "x",         "y",           "alt",
                                       "heading",      "pitch",     "fov",       "distance",    "fog",
                                       "exaggeration", "lat",       "lon",       "look_at_lat", "look_at_lon",
                                       "look_at_alt",  "tolerance", "sea_level", "refraction",  "look_at_x",
                                       "look_at_y"};

const RenderParam* render_row(const std::string& name) {
  const bool taken = std::find(std::begin(kTextRows), std::end(kTextRows), name) != std::end(kTextRows) ||
                     std::find(std::begin(kNumberRows), std::end(kNumberRows), name) != std::end(kNumberRows);
  if (!taken) return nullptr;
  for (const RenderParam& p : render_params())
    if (p.name == name) return &p;
  return nullptr;
}

std::string shown(py::handle v) { return py::repr(v).cast<std::string>(); }

double number(const RenderParam& p, py::handle v) {
  double d = 0;
  // Python and numpy numbers; not True/False, not text (the CLI's flags are numbers, not words).
  if (py::isinstance<py::bool_>(v) || !(py::hasattr(v, "__float__") || py::hasattr(v, "__index__")))
    throw py::value_error(p.name + ": " + shown(v) + " is not a number");
  try {
    d = v.cast<double>();
  } catch (const py::cast_error&) {
    throw py::value_error(p.name + ": " + shown(v) + " is not a number");
  }
  if (auto e = domain_error(p, d)) throw py::value_error(p.name + ": " + *e);
  return d;
}

std::string text(const RenderParam& p, py::handle v) {
  if (!py::isinstance<py::str>(v)) throw py::value_error(p.name + ": " + shown(v) + " is not a string");
  std::string s = v.cast<std::string>();
  if (!p.values.empty())
    if (auto e = choice_error(p, s)) throw py::value_error(p.name + ": " + *e);
  return s;  // colours (sky, water) are checked by ViewFlags::scene(), as the CLI's
}

}  // namespace

RenderCall render_call(const py::kwargs& kwargs) {
  RenderCall call;
  ViewFlags& f = call.flags;
  std::optional<double> look_at_x, look_at_y;
  for (const auto& [key, value] : kwargs) {
    const std::string name = key.cast<std::string>();
    if (name == "depth") {
      if (!py::isinstance<py::bool_>(value)) throw py::value_error("depth: " + shown(value) + " is not True or False");
      call.depth = value.cast<bool>();
      continue;
    }
    if (name == "threads") {  // as --threads: 0 every core
      if (py::isinstance<py::bool_>(value) || !py::isinstance<py::int_>(value) || value.cast<long long>() < 0 ||
          value.cast<long long>() > 4096)
        throw py::value_error("threads: " + shown(value) + " is not a whole number in [0, 4096] (0: every core)");
      f.threads = value.cast<int>();
      continue;
    }
    if (name == "camera") {  // as --camera FILE: keys as the flags; keywords override it
      f.camera_file = py::str(value).cast<std::string>();
      continue;
    }
    const RenderParam* p = render_row(name);
    const auto& rows = render_params();
    if (!p && std::any_of(rows.begin(), rows.end(), [&](const RenderParam& r) { return r.name == name; }))
      throw py::type_error("render() does not take '" + name + "' (voxel render and GET /v1/render do; docs/api.md)");
    if (!p) throw py::type_error("render() got an unexpected keyword argument '" + name + "'");
    if (value.is_none()) continue;  // None: not given (the default)
    if (p->type == "string") {
      const std::string s = text(*p, value);
      if (name == "quality") f.quality = s;
      if (name == "alt_ref") f.alt_ref = s;
      if (name == "sky") f.sky = s;
      if (name == "water") f.water = s;
      if (name == "curvature") f.curvature = s;
      continue;
    }
    const double v = number(*p, value);
    if (name == "width") f.width = int(v);  // whole and within the table's sides (domain_error)
    if (name == "height") f.height = int(v);
    for (auto [row, slot] : {std::pair{"x", &f.x},
                             {"y", &f.y},
                             {"alt", &f.alt},
                             {"heading", &f.heading},
                             {"pitch", &f.pitch},
                             {"fov", &f.fov},
                             {"distance", &f.distance},
                             {"fog", &f.fog},
                             {"exaggeration", &f.exaggeration},
                             {"lat", &f.lat},
                             {"lon", &f.lon},
                             {"look_at_lat", &f.look_at_lat},
                             {"look_at_lon", &f.look_at_lon},
                             {"look_at_alt", &f.look_at_alt},
                             {"tolerance", &f.tolerance},
                             {"sea_level", &f.sea_level},
                             {"refraction", &f.refraction},
                             {"look_at_x", &look_at_x},
                             {"look_at_y", &look_at_y}})
      if (name == row) *slot = v;
  }
  if (look_at_x.has_value() != look_at_y.has_value())
    throw py::value_error(std::string(look_at_x ? "look_at_y" : "look_at_x") +
                          ": is missing (give both look_at_x and look_at_y)");
  // --look-at X,Y: number_text reads back as the same double.
  if (look_at_x) f.look_at = number_text(*look_at_x) + "," + number_text(*look_at_y);
  if (f.look_at_alt && f.look_at.empty() && !f.look_at_lat && !f.look_at_lon)
    throw py::value_error("look_at_alt: needs look_at_x and look_at_y (or look_at_lat and look_at_lon)");
  return call;
}

std::string render_keywords_doc() {
  std::string doc =
      "render(**keywords) -> Image: a view of the dataset, as `voxel render --dataset DIR` with the same "
      "flags (GET /v1/render's parameters; docs/api.md). Unset values take the CLI's defaults: the map "
      "centre, 50 m above the highest point, the renderer's camera. Bad values raise ValueError naming the "
      "keyword.\n\n";
  for (const RenderParam& p : render_params()) {
    if (!render_row(p.name)) continue;
    doc += p.name + " (" + p.type + (p.unit.empty() ? "" : ", " + p.unit);
    if (!p.default_value.is_null()) doc += ", default " + p.default_value.dump();
    doc += "): " + p.description + "\n";
  }
  doc +=
      "camera (str): a JSON camera file, as --camera; keywords override it.\n"
      "threads (int, default 0): render threads, 0 every core.\n"
      "depth (bool, default False): also the depth, Image.depth (H x W float32).\n";
  return doc;
}

}  // namespace voxel::python
