// The tile PNG readers (height and colour tiles): any bytes as a PNG file.
#include <cstdint>

#include "fuzz_input_file.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/png.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  voxel::fuzz::InputFile file(data, size);
  try {
    (void)voxel::read_png_grey(file.path());
  } catch (const voxel::Error&) {
  }
  try {
    (void)voxel::read_png_rgb(file.path());
  } catch (const voxel::Error&) {
  }
  return 0;
}
