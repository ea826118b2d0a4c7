#pragma once
// Text with FreeType: one face at one pixel size, drawn white with a dark halo so it reads on sky
// and terrain alike.
#include <memory>
#include <string>

#include "voxel/core/image.hpp"

namespace voxel::overlay {

class Font {
 public:
  // Throws Error(path) when the file is missing or FreeType cannot read it.
  Font(const std::string& path, int pixel_size);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  int width(const std::string& utf8) const;  // advance of the whole text, pixels
  int ascent() const;                        // pixels above the baseline
  // Draws `utf8` with its left end at x and its baseline at y; clipped to the image.
  void draw(Image& image, const std::string& utf8, int x, int y, Rgb colour, Rgb halo) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxel::overlay
