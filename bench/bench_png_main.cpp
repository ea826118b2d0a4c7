// voxel_bench_png [COLOR.png HEIGHT.png]: the encoding time of a served frame on its own: libpng for
// each zlib level and filter choice (to choose config png.zlib_level / png.encoder by measurement),
// then every codec the server uses (PNG in one libdeflate stream and in 2 parts, TurboJPEG in 1 and
// 2 strips, WebP).
// Renders one 1280x720 and one 640x480 `fast` frame (a Comanche map pair if given, else the
// generated test dataset), then encodes each 15 times per setting; prints the median ms and bytes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "server_test_support.hpp"
#include "voxel/codec/codec.hpp"
#include "voxel/codec/png.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/map_pair.hpp"
#include "voxel/render/png.hpp"
#include "voxel/render/render.hpp"

int main(int argc, char** argv) {
  voxel::test::TempDir dir;
  std::shared_ptr<voxel::Terrain> terrain;
  voxel::Camera cam;
  if (argc == 3) {
    terrain = voxel::open_map_pair(argv[1], argv[2]);
    cam.x = 512, cam.y = 800, cam.z = 200, cam.pitch_deg = -10, cam.distance = 1000;
  } else {
    voxel::test::write_generated_dataset(dir / "hills");
    terrain = voxel::open_dataset(dir / "hills", std::make_shared<voxel::TileCache>());
    cam.x = 150, cam.y = 190, cam.z = 150, cam.pitch_deg = -20, cam.distance = 1000;
  }
  auto median_ms = [](auto&& encode, std::size_t& bytes) {
    std::vector<double> ms;
    for (int i = 0; i < 15; ++i) {
      auto t0 = std::chrono::steady_clock::now();
      bytes = encode().size();
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  };
  std::vector<voxel::Image> frames;
  for (auto [w, h] : {std::pair{1280, 720}, std::pair{640, 480}}) {
    cam.width = w;
    cam.height = h;
    frames.push_back(voxel::render(*terrain, cam, voxel::Scene{}, voxel::quality_preset("fast")).image);
  }
  std::printf("%-9s %-5s %-9s %10s %10s\n", "size", "zlib", "filter", "median_ms", "bytes");
  for (const voxel::Image& image : frames)
    for (int level : {0, 1, 2, 3, 6, 9})
      for (bool none : {true, false}) {
        std::size_t bytes = 0;
        double ms = median_ms([&] { return voxel::codec::encode_png_libpng(image, level, none); }, bytes);
        std::printf("%4dx%-4d %-5d %-9s %10.2f %10zu\n", image.width, image.height, level, none ? "none" : "adaptive",
                    ms, bytes);
      }
  std::printf("\n%-9s %-16s %7s %10s %10s\n", "size", "codec", "threads", "median_ms", "bytes");
  namespace codec = voxel::codec;
  for (const voxel::Image& image : frames)
    for (auto [format, threads] : {std::pair{codec::ImageFormat::png, 1}, std::pair{codec::ImageFormat::png, 2},
                                   std::pair{codec::ImageFormat::jpeg, 1}, std::pair{codec::ImageFormat::jpeg, 2},
                                   std::pair{codec::ImageFormat::webp, 1}}) {
      codec::EncodeOptions eo;
      eo.threads = threads;
      std::size_t bytes = 0;
      double ms = median_ms([&] { return codec::encode(image, format, eo); }, bytes);
      std::printf("%4dx%-4d %-16s %7d %10.2f %10zu\n", image.width, image.height,
                  format == codec::ImageFormat::png ? (threads > 1 ? "png (parts)" : "png (libdeflate)")
                                                    : codec::format_name(format),
                  threads, ms, bytes);
    }
  return 0;
}
