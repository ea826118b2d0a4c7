#include "voxel/render/map_pair.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "pyramid.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/png.hpp"

namespace voxel {

namespace {

// A terrain held whole in memory: one tile per level, tile_size = the larger side of level 0.
class MemoryTerrain final : public Terrain {
 public:
  MemoryTerrain(TerrainInfo info, Tile level0) : info_(std::move(info)) {
    levels_.push_back(std::make_shared<const Tile>(std::move(level0)));
    // Coarser levels until the smaller side would drop below 4 samples.
    while (std::min(levels_.back()->w, levels_.back()->h) >= 8)
      levels_.push_back(std::make_shared<const Tile>(downsample_tile(*levels_.back())));
    info_.levels = int(levels_.size());
    info_.tile_size = std::max(info_.width, info_.height);
    auto [lo, hi] = std::minmax_element(levels_[0]->code.begin(), levels_[0]->code.end());
    info_.min_m = info_.offset + info_.scale * *lo;
    info_.max_m = info_.offset + info_.scale * *hi;
    info_.version = content_hash(*levels_[0]);
  }
  const TerrainInfo& info() const override { return info_; }
  std::shared_ptr<const Tile> tile(int level, int tx, int ty) const override {
    if (level < 0 || level >= int(levels_.size()) || tx != 0 || ty != 0)
      throw Error(info_.name,
                  "no tile L" + std::to_string(level) + " " + std::to_string(tx) + "_" + std::to_string(ty));
    return levels_[level];
  }

 private:
  TerrainInfo info_;
  std::vector<std::shared_ptr<const Tile>> levels_;
};

// Bilinear upscaling by an integer factor on a periodic grid, sample centres aligned as a canvas
// scales an image (high-res centre (i + 0.5) / n - 0.5 in low-res samples).
std::vector<std::uint16_t> upscale_codes(const std::vector<std::uint16_t>& src, int w, int h, int n) {
  const int W = w * n, H = h * n;
  std::vector<std::uint16_t> out(std::size_t(W) * H);
  for (int j = 0; j < H; ++j) {
    double v = (j + 0.5) / n - 0.5;
    int j0 = int(std::floor(v));
    double fy = v - j0;
    int ja = (j0 % h + h) % h, jb = ((j0 + 1) % h + h) % h;
    for (int i = 0; i < W; ++i) {
      double u = (i + 0.5) / n - 0.5;
      int i0 = int(std::floor(u));
      double fx = u - i0;
      int ia = (i0 % w + w) % w, ib = ((i0 + 1) % w + w) % w;
      double top = src[std::size_t(ja) * w + ia] * (1 - fx) + src[std::size_t(ja) * w + ib] * fx;
      double bot = src[std::size_t(jb) * w + ia] * (1 - fx) + src[std::size_t(jb) * w + ib] * fx;
      out[std::size_t(j) * W + i] = std::uint16_t(std::lround(top * (1 - fy) + bot * fy));
    }
  }
  return out;
}

std::vector<Rgb> upscale_colors(const std::vector<Rgb>& src, int w, int h, int n) {
  const int W = w * n, H = h * n;
  std::vector<Rgb> out(std::size_t(W) * H);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) out[std::size_t(j) * W + i] = src[std::size_t(j / n) * w + i / n];
  return out;
}

// The integer factor between two sizes on both axes, or 0 when there is none.
int integer_factor(int small_w, int small_h, int big_w, int big_h) {
  if (big_w % small_w || big_h % small_h) return 0;
  int n = big_w / small_w;
  return big_h / small_h == n ? n : 0;
}

}  // namespace

std::pair<std::string, std::string> split_map_argument(const std::string& arg) {
  auto colon = arg.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == arg.size())
    throw Error("--map", "'" + arg + "' is not COLOR.png:HEIGHT.png");
  return {arg.substr(0, colon), arg.substr(colon + 1)};
}

std::shared_ptr<Terrain> open_map_pair(const std::string& color_png, const std::string& height_png,
                                       const NoticeFn& notice) {
  Image color = read_png_rgb(color_png);
  GreyImage height = read_png_grey(height_png);
  std::vector<std::uint16_t> codes(height.value.size());
  // 8-bit v -> v * 256 (scale 1/256); 16-bit heights keep their code with scale 1/256 too, so a
  // 16-bit grey map reads as code / 256 m. Either way one cell is one metre.
  for (std::size_t i = 0; i < codes.size(); ++i)
    codes[i] = height.bits == 8 ? std::uint16_t(height.value[i] << 8) : height.value[i];
  std::vector<Rgb> colors(std::size_t(color.width) * color.height);
  std::memcpy(colors.data(), color.rgb.data(), color.rgb.size());
  int W = std::max(color.width, height.width), H = std::max(color.height, height.height);
  if (height.width != color.width || height.height != color.height) {
    bool height_small = height.width <= color.width && height.height <= color.height;
    bool color_small = color.width <= height.width && color.height <= height.height;
    int n = height_small  ? integer_factor(height.width, height.height, color.width, color.height)
            : color_small ? integer_factor(color.width, color.height, height.width, height.height)
                          : 0;
    auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
    if (n == 0)
      throw Error(height_png, "height map is " + size(height.width, height.height) + " but colour map " + color_png +
                                  " is " + size(color.width, color.height) +
                                  ": sizes must be equal or differ by one integer factor on both axes");
    if (height_small) {
      codes = upscale_codes(codes, height.width, height.height, n);
      if (notice)
        notice("height map " + height_png + " is " + size(height.width, height.height) + ": scaled up x" +
               std::to_string(n) + " (bilinear) to the colour map's " + size(W, H));
    } else {
      colors = upscale_colors(colors, color.width, color.height, n);
      if (notice)
        notice("colour map " + color_png + " is " + size(color.width, color.height) + ": scaled up x" +
               std::to_string(n) + " (nearest) to the height map's " + size(W, H));
    }
  }
  auto name =
      std::filesystem::path(color_png).stem().string() + "+" + std::filesystem::path(height_png).stem().string();
  return make_memory_terrain(W, H, std::move(codes), std::move(colors), 1.0 / 256, 0, true, name);
}

std::shared_ptr<Terrain> make_memory_terrain(int width, int height, std::vector<std::uint16_t> codes,
                                             std::vector<Rgb> colors, double scale, double offset, bool periodic,
                                             const std::string& name) {
  if (width < 1 || height < 1) throw Error(name, "terrain must be at least 1x1");
  if (codes.size() != std::size_t(width) * height || colors.size() != codes.size())
    throw Error(name, "terrain arrays do not match " + std::to_string(width) + "x" + std::to_string(height));
  TerrainInfo info;
  info.name = name;
  info.width = width;
  info.height = height;
  info.periodic = periodic;
  info.bits = 16;
  info.scale = scale;
  info.offset = offset;
  info.cell_size_m = 1;
  Tile t;
  t.w = width;
  t.h = height;
  t.code = std::move(codes);
  t.color = std::move(colors);
  return std::make_shared<MemoryTerrain>(std::move(info), std::move(t));
}

}  // namespace voxel
