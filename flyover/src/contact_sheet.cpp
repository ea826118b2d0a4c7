// Contact sheet: evenly spaced frames as area-averaged thumbnails on a grid.
#include <algorithm>
#include <cmath>

#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"

namespace voxel {

namespace {

constexpr int kGutter = 4;
constexpr std::uint8_t kGutterGrey = 40;

// Box filter: each thumbnail pixel is the mean of the source pixels its footprint covers
// (at least one), so downscaling does not alias the terrain's fine texture.
void draw_thumbnail(const Image& src, Image& dst, int ox, int oy, int tw, int th) {
  for (int r = 0; r < th; ++r) {
    const int y0 = int(std::int64_t(r) * src.height / th);
    const int y1 = std::max(y0 + 1, int(std::int64_t(r + 1) * src.height / th));
    for (int c = 0; c < tw; ++c) {
      const int x0 = int(std::int64_t(c) * src.width / tw);
      const int x1 = std::max(x0 + 1, int(std::int64_t(c + 1) * src.width / tw));
      std::uint64_t sum[3] = {0, 0, 0};
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const std::uint8_t* p = src.pixel(x, y);
          for (int k = 0; k < 3; ++k) sum[k] += p[k];
        }
      const std::uint64_t n = std::uint64_t(y1 - y0) * std::uint64_t(x1 - x0);
      std::uint8_t* q = dst.pixel(ox + c, oy + r);
      for (int k = 0; k < 3; ++k) q[k] = std::uint8_t((sum[k] + n / 2) / n);
    }
  }
}

}  // namespace

std::vector<int> contact_sheet_frames(FrameRange range, int count) {
  std::vector<int> out;
  const int n = range.last - range.first + 1;
  if (count <= 0 || n <= 0) return out;
  if (count >= n) {
    for (int k = range.first; k <= range.last; ++k) out.push_back(k);
    return out;
  }
  for (int i = 0; i < count; ++i) {
    const int k = count == 1 ? range.first : range.first + int(std::llround(double(i) * (n - 1) / double(count - 1)));
    if (out.empty() || out.back() != k) out.push_back(k);
  }
  return out;
}

Image make_contact_sheet(const std::vector<Image>& images, const ContactSheetSettings& settings) {
  if (images.empty()) throw Error("contact_sheet", "no frames to show");
  const Image& first = images.front();
  const int tw = settings.thumb_width;
  const int th = std::max(1, int(std::lround(double(tw) * first.height / first.width)));
  const int cols = std::min<int>(settings.columns, int(images.size()));
  const int rows = (int(images.size()) + cols - 1) / cols;
  Image sheet(kGutter + cols * (tw + kGutter), kGutter + rows * (th + kGutter));
  std::fill(sheet.rgb.begin(), sheet.rgb.end(), kGutterGrey);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const int col = int(i) % cols, row = int(i) / cols;
    draw_thumbnail(images[i], sheet, kGutter + col * (tw + kGutter), kGutter + row * (th + kGutter), tw, th);
  }
  return sheet;
}

}  // namespace voxel
