// The Python module `voxel`: datasets opened and rendered, DEMs ingested, images as numpy arrays.
#include "bindings.hpp"

#include <algorithm>

#include "voxel/render/params.hpp"

namespace voxel::python {

std::string keyword_of_subject(const std::string& subject) {
  if (auto names = names_of_field(subject)) return names->param;
  if (subject.rfind("--", 0) != 0) return "";
  for (const RenderParam& p : render_params())
    if (p.flag.substr(0, p.flag.find(' ')) == subject) return p.name;
  std::string name = subject.substr(2);  // --cell-size -> cell_size, as the keywords are spelt
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

py::value_error value_error(const Error& e) {
  const std::string keyword = keyword_of_subject(e.subject());
  return py::value_error(keyword.empty() ? e.what() : keyword + ": " + e.message());
}

}  // namespace voxel::python

PYBIND11_MODULE(voxel, m) {
  m.doc() =
      "Voxel Space terrain rendering: voxel.open(DIR).render(x=, y=, alt=, ...) -> Image (np.asarray(img) "
      "is H x W x 3 uint8), voxel.ingest(DEM, out=DIR, **options).";
  m.attr("__version__") = VOXEL_VERSION;
  voxel::python::bind_image(m);
  voxel::python::bind_dataset(m);
  voxel::python::bind_ingest(m);
}
