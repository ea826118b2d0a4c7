// voxel.Image and voxel.read_png. The pixels are one numpy array, img.pixels (np.asarray(img) is
// the same array): H x W x 3 uint8, a view of the image's own buffer (no copy), which the array
// keeps alive. save() writes as `voxel render --out` does, _repr_png_ shows the image in Jupyter.
#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "py_image.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/core/atomic_file.hpp"
#include "voxel/render/params.hpp"
#include "voxel/render/png.hpp"

namespace voxel::python {

namespace {

py::array_t<std::uint8_t> pixels(py::object self) {
  PyImage& img = self.cast<PyImage&>();
  const py::ssize_t w = img.image.width, h = img.image.height;
  return py::array_t<std::uint8_t>({h, w, py::ssize_t(3)}, {w * 3, py::ssize_t(3), py::ssize_t(1)},
                                   img.image.rgb.data(), self);
}

py::object depth(py::object self) {
  PyImage& img = self.cast<PyImage&>();
  if (!img.depth) return py::none();
  const py::ssize_t w = img.depth->width, h = img.depth->height;
  return py::array_t<float>({h, w}, {w * py::ssize_t(sizeof(float)), py::ssize_t(sizeof(float))},
                            img.depth->depth.data(), self);
}

// As `voxel render --out PATH [--jpeg-quality Q]` (cli_render.cpp): the format from the extension,
// PNG by libpng at zlib level 6, the pose as metadata, so the file is byte for byte the CLI's.
void save(const PyImage& img, const std::string& path, int jpeg_quality) {
  const auto format = codec::format_from_path(path);
  if (!format) throw py::value_error("path: \"" + path + "\" must end in .png, .jpg, .jpeg or .webp");
  if (auto e = domain_error(render_param("jpeg_quality"), jpeg_quality)) throw py::value_error("jpeg_quality: " + *e);
  py::gil_scoped_release release;
  if (*format == codec::ImageFormat::png) {
    codec::PngOptions png{codec::PngEncoder::libpng, 6};
    png.pose = img.pose;
    codec::write_png(path, img.image, png);
  } else {
    codec::EncodeOptions eo;
    eo.quality = jpeg_quality;
    eo.pose = img.pose;
    write_file_atomically(path, codec::encode(img.image, *format, eo));
  }
}

py::bytes repr_png(const PyImage& img) {
  std::vector<std::uint8_t> png;
  {
    py::gil_scoped_release release;
    png = codec::encode_png(img.image, codec::PngOptions{codec::PngEncoder::fast, 1});
  }
  return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
}

}  // namespace

void bind_image(py::module_& m) {
  py::class_<PyImage>(m, "Image",
                      "An RGB image: .pixels (= np.asarray(img)) is H x W x 3 uint8; .depth is H x W float32 "
                      "(cells along the view axis, inf for sky) after render(depth=True), else None.")
      .def_property_readonly("width", [](const PyImage& i) { return i.image.width; })
      .def_property_readonly("height", [](const PyImage& i) { return i.image.height; })
      .def_property_readonly("shape", [](const PyImage& i) { return py::make_tuple(i.image.height, i.image.width, 3); })
      .def_property_readonly("pixels", &pixels, "H x W x 3 uint8 numpy array, a view of the image (no copy)")
      .def_property_readonly("depth", &depth, "H x W float32 numpy array after render(depth=True), else None")
      .def_property_readonly(
          "stats", [](const PyImage& i) { return py::module_::import("json").attr("loads")(i.stats.dump()); },
          "the render's figures: ms, tiles_used, warnings, started and finished (time.monotonic() seconds)")
      .def(
          "__array__",
          [](py::object self, py::object dtype, py::object copy) {
            py::object a = pixels(self);
            if (!dtype.is_none()) a = a.attr("astype")(dtype);
            if (!copy.is_none() && copy.cast<bool>()) a = a.attr("copy")();
            return a;
          },
          py::arg("dtype") = py::none(), py::arg("copy") = py::none())
      .def_property_readonly(
          "pose",
          [](const PyImage& i) -> py::object {
            if (i.pose.empty()) return py::none();
            return py::module_::import("json").attr("loads")(i.pose);
          },
          "render(): the still's pose (camera, scene, quality, dataset; what `voxel render --camera` reads back), "
          "else None")
      .def("save", &save, py::arg("path"), py::arg("jpeg_quality") = 85,
           "Write PNG, JPEG or WebP by the extension, as `voxel render --out PATH`.")
      .def("_repr_png_", &repr_png, "PNG bytes (Jupyter shows the image)")
      .def("__repr__", [](const PyImage& i) {
        return "<voxel.Image " + std::to_string(i.image.width) + "x" + std::to_string(i.image.height) +
               (i.depth ? " with depth>" : ">");
      });
  m.def(
      "read_png",
      [](const std::string& path) {
        try {
          py::gil_scoped_release release;
          return PyImage{read_png_rgb(path), std::nullopt, nlohmann::json::object(), {}};
        } catch (const Error& e) {
          throw py::value_error(e.what());
        }
      },
      py::arg("path"), "Read an RGB PNG (a view `voxel render` wrote) as a voxel.Image.");
}

}  // namespace voxel::python
