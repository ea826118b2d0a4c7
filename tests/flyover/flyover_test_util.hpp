#pragma once
// Terrain and folders for the flyover tests: rough generated terrain (value noise with sharp
// spikes, so a path that ignored the ground would hit it), the real Comanche C1W/D1 map from the
// shared data (skipped when absent), and scratch folders.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "voxel/codec/png.hpp"
#include "voxel/render/map_pair.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/terrain.hpp"

namespace flyover_test {

// Heights 0..~600 m in codes of 0.01 m: smooth hills, a ridge and random 1-cell spikes.
inline std::shared_ptr<voxel::Terrain> rough_terrain(int w, int h, bool periodic, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::vector<double> lattice(17 * 17);
  for (auto& v : lattice) v = uni(rng);
  std::vector<std::uint16_t> codes(std::size_t(w) * h);
  std::vector<voxel::Rgb> colors(codes.size());
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      // bilinear value noise on a 16 x 16 lattice, wrapped so periodic maps tile
      const double gx = double(i) / w * 16, gy = double(j) / h * 16;
      const int x0 = int(gx), y0 = int(gy);
      const double fx = gx - x0, fy = gy - y0;
      auto L = [&](int a, int b) { return lattice[std::size_t((b % 16) * 17 + (a % 16))]; };
      double n = (L(x0, y0) * (1 - fx) + L(x0 + 1, y0) * fx) * (1 - fy) +
                 (L(x0, y0 + 1) * (1 - fx) + L(x0 + 1, y0 + 1) * fx) * fy;
      double metres = 350 * n + 60 * std::sin(i * 0.37) * std::cos(j * 0.23);
      if (uni(rng) < 0.01) metres += 200 * uni(rng);  // spikes: what clearance must survive
      metres = std::clamp(metres + 80, 0.0, 650.0);
      const std::size_t k = std::size_t(j) * w + i;
      codes[k] = std::uint16_t(std::lround(metres * 100));
      const auto g = std::uint8_t(std::clamp(metres / 650 * 255, 0.0, 255.0));
      colors[k] = {std::uint8_t(g / 2), g, std::uint8_t(255 - g)};
    }
  return voxel::make_memory_terrain(w, h, std::move(codes), std::move(colors), 0.01, 0.0, periodic, "rough");
}

inline std::string comanche_dir() { return std::string(VOXEL_SHARED_DATA) + "/comanche"; }

inline bool have_comanche() {
  return std::filesystem::exists(comanche_dir() + "/C1W.png") && std::filesystem::exists(comanche_dir() + "/D1.png");
}

inline std::shared_ptr<voxel::Terrain> comanche_c1w() {
  return voxel::open_map_pair(comanche_dir() + "/C1W.png", comanche_dir() + "/D1.png");
}

// A classic map pair of w x w samples, c.png (colour) and h.png (8-bit heights 10..110), in `dir`:
// smooth waves whose colour follows the height. Returns the two images written.
struct WaveMap {
  voxel::Image color;
  voxel::GreyImage height;
};
inline WaveMap write_wave_map_pair(const std::filesystem::path& dir, int w = 128) {
  voxel::Image color(w, w);
  voxel::GreyImage height{w, w, 8, std::vector<std::uint16_t>(std::size_t(w) * w)};
  for (int j = 0; j < w; ++j)
    for (int i = 0; i < w; ++i) {
      const auto v = std::uint8_t(60 + 50 * std::sin(i * 0.1) * std::cos(j * 0.13));
      height.value[std::size_t(j) * w + i] = v;
      auto* p = color.pixel(i, j);
      p[0] = v;
      p[1] = std::uint8_t(255 - v);
      p[2] = 90;
    }
  voxel::codec::write_png((dir / "c.png").string(), color);
  voxel::codec::write_png((dir / "h.png").string(), height);
  return {std::move(color), std::move(height)};
}

// A fresh folder under the build tree's temp dir, removed when the object goes.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name) {
    path = std::filesystem::temp_directory_path() / ("voxel_flyover_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
};

}  // namespace flyover_test
