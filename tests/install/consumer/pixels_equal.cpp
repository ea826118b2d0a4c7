// Exit 0 when two PNGs hold the same RGB pixels (decoded by the installed renderer's libpng reader),
// else 1 with the number of pixels that differ.
// Usage: pixels_equal A.png B.png
#include <cstdio>
#include <exception>

#include "voxel/render/png.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s A.png B.png\n", argv[0]);
    return 2;
  }
  try {
    const voxel::Image a = voxel::read_png_rgb(argv[1]), b = voxel::read_png_rgb(argv[2]);
    if (a.width != b.width || a.height != b.height) {
      std::printf("sizes differ: %dx%d and %dx%d\n", a.width, a.height, b.width, b.height);
      return 1;
    }
    long differ = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) differ += !(a.at(x, y) == b.at(x, y));
    if (differ) std::printf("%ld of %d pixels differ\n", differ, a.width * a.height);
    return differ ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pixels_equal: %s\n", e.what());
    return 2;
  }
}
