#pragma once
// Images in memory: 8-bit RGB colour (row-major, row 0 at the top) and a float depth buffer.
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "voxel/core/block_pool.hpp"
#include "voxel/core/prefault.hpp"

namespace voxel {

// An allocator that leaves elements made without a value as they come (no zeroing): for buffers
// written whole before they are read, such as a render's frame (zeroing 6 MB for a 1920x1080
// frame cost 7 % of a `fast` render). Elements given a value get it as usual. Buffers of 1 MiB and
// more come from the block pool (block_pool.hpp): huge pages, reused when freed.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    return static_cast<T*>(bytes < kLargeBufferBytes ? ::operator new(bytes) : allocate_block(bytes));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargeBufferBytes)
      ::operator delete(p);
    else
      free_block(p, bytes);
  }
  template <class U>
  bool operator==(const UninitializedAllocator<U>&) const noexcept {
    return true;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) == 0)
      ::new (static_cast<void*>(p)) U;
    else
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t, UninitializedAllocator<std::uint8_t>> rgb;  // width * height * 3 bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0) {}  // black
  // Storage left as it comes, for a caller that writes every pixel.
  struct Uninitialized {};
  Image(int w, int h, Uninitialized) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3) {}
  std::uint8_t* pixel(int c, int r) { return rgb.data() + (std::size_t(r) * width + c) * 3; }
  const std::uint8_t* pixel(int c, int r) const { return rgb.data() + (std::size_t(r) * width + c) * 3; }
  Rgb at(int c, int r) const {
    auto p = pixel(c, r);
    return {p[0], p[1], p[2]};
  }
};

// Depth along the camera's forward axis f, in cells, per pixel; +infinity where the pixel shows sky.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;
  DepthImage() = default;
  DepthImage(int w, int h);
  float at(int c, int r) const { return depth[std::size_t(r) * width + c]; }
};

// Grey raster of 8- or 16-bit values (heights). `bits` is 8 or 16; values are stored widened.
struct GreyImage {
  int width = 0, height = 0, bits = 8;
  std::vector<std::uint16_t> value;
  std::uint16_t at(int c, int r) const { return value[std::size_t(r) * width + c]; }
};

}  // namespace voxel
