// PNG reading over libpng. Reading errors never escape as longjmp: each call owns its setjmp frame and
// converts libpng's message into a voxel::Error naming the file.
#include "voxel/render/png.hpp"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "voxel/core/error.hpp"

namespace voxel {

namespace {

struct File {
  std::FILE* f = nullptr;
  explicit File(const std::string& path) : f(std::fopen(path.c_str(), "rb")) {}
  // A stream of its own on a descriptor the caller keeps (a duplicate, read from the start).
  explicit File(int fd) {
    const int own = ::fcntl(fd, F_DUPFD_CLOEXEC, 0);
    if (own < 0) return;
    f = ::fdopen(own, "rb");
    if (!f)
      ::close(own);
    else
      std::rewind(f);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() {
    if (f) std::fclose(f);
  }
};

void check_size(const std::string& path, std::uint32_t w, std::uint32_t h) {
  if (w == 0 || h == 0) throw Error(path, "PNG has zero width or height");
  if (w > std::uint32_t(kMaxPngSide) || h > std::uint32_t(kMaxPngSide) || std::int64_t(w) * h > kMaxPngPixels)
    throw Error(path, "PNG is " + std::to_string(w) + "x" + std::to_string(h) + ", over the limit of " +
                          std::to_string(kMaxPngSide) + " per side / " + std::to_string(kMaxPngPixels) + " pixels");
}

void open_check(const std::string& path, const File& file) {
  if (!file.f) throw Error(path, std::string("cannot open: ") + std::strerror(errno));
  unsigned char sig[8];
  std::size_t n = std::fread(sig, 1, 8, file.f);
  if (n < 8 || png_sig_cmp(sig, 0, 8) != 0) throw Error(path, "not a PNG file (bad signature)");
  std::rewind(file.f);
}

// libpng's error callback: keep the message, then longjmp back into the reader.
void on_png_error(png_structp png, png_const_charp msg) {
  auto* out = static_cast<std::string*>(png_get_error_ptr(png));
  if (out) *out = msg;
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

// A libpng reader on `file` (its signature checked first) whose errors longjmp, with their text
// in `message`, to the setjmp(png_jmpbuf(png)) frame of the function that holds it; destroyed
// with it, on every path out of that function.
struct PngReader {
  std::string message;
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngReader(const std::string& path, const File& file) {
    open_check(path, file);
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, on_png_error, on_png_warning);
    info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
      png_destroy_read_struct(&png, nullptr, nullptr);
      throw Error(path, "out of memory creating a PNG reader");
    }
    png_init_io(png, file.f);
  }
  PngReader(const PngReader&) = delete;
  PngReader& operator=(const PngReader&) = delete;
  ~PngReader() { png_destroy_read_struct(&png, &info, nullptr); }
};

}  // namespace

namespace {

PngHeader header_of(const std::string& path, const File& file) {
  PngHeader header;
  {
    PngReader r(path, file);
    if (setjmp(png_jmpbuf(r.png))) throw Error(path, "corrupt PNG: " + r.message);
    png_read_info(r.png, r.info);
    header.width = int(png_get_image_width(r.png, r.info));
    header.height = int(png_get_image_height(r.png, r.info));
    header.bit_depth = png_get_bit_depth(r.png, r.info);
    header.color_type = png_get_color_type(r.png, r.info);
  }
  std::rewind(file.f);
  return header;
}

Image rgb_of(const std::string& path, const File& file) {
  PngHeader header = header_of(path, file);  // names the file when missing, not a PNG or corrupt
  check_size(path, std::uint32_t(header.width), std::uint32_t(header.height));
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_stdio(&img, file.f)) throw Error(path, std::string("corrupt PNG: ") + img.message);
  img.format = PNG_FORMAT_RGB;
  Image out(int(img.width), int(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr)) {
    std::string msg = img.message;
    png_image_free(&img);
    throw Error(path, "corrupt or truncated PNG: " + msg);
  }
  return out;
}

GreyImage grey_of(const std::string& path, const File& file) {
  PngReader r(path, file);
  png_structp png = r.png;
  png_infop info = r.info;
  GreyImage out;
  std::vector<png_bytep> rows;
  std::vector<std::uint8_t> raw;
  std::string refusal;
  if (setjmp(png_jmpbuf(png))) throw Error(path, "corrupt or truncated PNG: " + r.message);
  png_read_info(png, info);
  png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
  if (type != PNG_COLOR_TYPE_GRAY && type != PNG_COLOR_TYPE_GRAY_ALPHA)
    refusal = "height PNG must be greyscale (8 or 16 bit), this one is colour type " + std::to_string(type);
  else if (w == 0 || h == 0 || w > std::uint32_t(kMaxPngSide) || h > std::uint32_t(kMaxPngSide) ||
           std::int64_t(w) * h > kMaxPngPixels)
    refusal = "PNG is " + std::to_string(w) + "x" + std::to_string(h) + ", outside the size limits";
  if (!refusal.empty()) throw Error(path, refusal);
  if (depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_strip_alpha(png);
  if (depth == 16) png_set_swap(png);  // little-endian uint16 in memory
  png_read_update_info(png, info);
  const int bytes = depth == 16 ? 2 : 1;
  raw.resize(std::size_t(w) * h * bytes);
  rows.resize(h);
  for (png_uint_32 r = 0; r < h; ++r) rows[r] = raw.data() + std::size_t(r) * w * bytes;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  out.width = int(w);
  out.height = int(h);
  out.bits = depth == 16 ? 16 : 8;
  out.value.resize(std::size_t(w) * h);
  if (bytes == 2)
    std::memcpy(out.value.data(), raw.data(), raw.size());
  else
    for (std::size_t i = 0; i < out.value.size(); ++i) out.value[i] = raw[i];
  return out;
}

}  // namespace

PngHeader read_png_header(const std::string& path) { return header_of(path, File(path)); }
Image read_png_rgb(const std::string& path) { return rgb_of(path, File(path)); }
GreyImage read_png_grey(const std::string& path) { return grey_of(path, File(path)); }
PngHeader read_png_header(int fd, const std::string& name) { return header_of(name, File(fd)); }
Image read_png_rgb(int fd, const std::string& name) { return rgb_of(name, File(fd)); }
GreyImage read_png_grey(int fd, const std::string& name) { return grey_of(name, File(fd)); }

}  // namespace voxel
