// Format names, extensions, Accept negotiation, the dispatching encode() and PSNR.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "voxel/codec/codec.hpp"
#include "voxel/codec/metadata.hpp"
#include "voxel/core/error.hpp"

namespace voxel::codec {

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
}  // namespace

std::optional<ImageFormat> format_from_name(std::string_view name) {
  if (name == "png") return ImageFormat::png;
  if (name == "jpeg" || name == "jpg") return ImageFormat::jpeg;
  if (name == "webp") return ImageFormat::webp;
  return std::nullopt;
}

std::optional<ImageFormat> format_from_path(const std::string& path) {
  std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext.empty()) return std::nullopt;
  return format_from_name(std::string_view(ext).substr(1));
}

std::optional<ImageFormat> format_from_accept(std::string_view accept) {
  std::optional<ImageFormat> best;
  double best_q = 0;
  while (!accept.empty()) {
    auto comma = accept.find(',');
    std::string_view item = trim(accept.substr(0, comma));
    accept = comma == std::string_view::npos ? std::string_view() : accept.substr(comma + 1);
    double q = 1;
    auto semi = item.find(';');
    std::string type = lower(trim(item.substr(0, semi)));
    if (semi != std::string_view::npos) {
      std::string params = lower(item.substr(semi + 1));
      auto qpos = params.find("q=");
      if (qpos != std::string::npos) q = std::strtod(params.c_str() + qpos + 2, nullptr);
    }
    std::optional<ImageFormat> f;
    if (type == "image/png")
      f = ImageFormat::png;
    else if (type == "image/jpeg")
      f = ImageFormat::jpeg;
    else if (type == "image/webp")
      f = ImageFormat::webp;
    if (f && q > best_q) best = f, best_q = q;
  }
  return best;
}

const char* format_name(ImageFormat f) {
  switch (f) {
    case ImageFormat::png:
      return "png";
    case ImageFormat::jpeg:
      return "jpeg";
    case ImageFormat::webp:
      return "webp";
  }
  return "?";
}

const char* mime_type(ImageFormat f) {
  switch (f) {
    case ImageFormat::png:
      return "image/png";
    case ImageFormat::jpeg:
      return "image/jpeg";
    case ImageFormat::webp:
      return "image/webp";
  }
  return "application/octet-stream";
}

std::vector<std::uint8_t> encode(const Image& image, ImageFormat format, const EncodeOptions& options) {
  if (options.quality < 1 || options.quality > 100)
    throw Error("quality", std::to_string(options.quality) + " is outside [1, 100]");
  if (image.width < 1 || image.height < 1) throw Error("image", "has no pixels");
  switch (format) {
    case ImageFormat::png:
      return encode_png(image, PngOptions{options.png_encoder, options.png_level, options.threads, options.pose});
    case ImageFormat::jpeg:
      if (options.pose.empty()) return encode_jpeg(image, options.quality, options.threads);
      return with_jpeg_metadata(encode_jpeg(image, options.quality, options.threads), options.pose);
    case ImageFormat::webp:
      if (options.pose.empty()) return encode_webp(image, options.quality);
      return with_webp_metadata(encode_webp(image, options.quality), image.width, image.height, options.pose);
  }
  throw Error("format", "unknown image format");
}

double psnr(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) throw Error("psnr", "images differ in size");
  double se = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    double d = double(a.rgb[i]) - double(b.rgb[i]);
    se += d * d;
  }
  if (se == 0) return 99;
  double mse = se / double(a.rgb.size());
  return 10 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace voxel::codec
