#include "font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <filesystem>
#include <vector>

#include "voxel/core/error.hpp"

namespace voxel::overlay {
namespace {

// Code points of text already checked as UTF-8 (params text_error); a stray byte reads as '?'.
std::vector<unsigned> code_points(const std::string& s) {
  std::vector<unsigned> out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    const int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || i + extra >= s.size() + (extra == 0)) {
      out.push_back('?');
      ++i;
      continue;
    }
    unsigned cp = extra == 0 ? c : c & (0x3F >> extra);
    for (int k = 1; k <= extra; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += extra + 1;
  }
  return out;
}

void blend(Image& image, int x, int y, Rgb c, int alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || alpha <= 0) return;
  std::uint8_t* p = &image.rgb[(std::size_t(y) * image.width + x) * 3];
  const int a = std::min(alpha, 255);
  p[0] = std::uint8_t((p[0] * (255 - a) + c.r * a + 127) / 255);
  p[1] = std::uint8_t((p[1] * (255 - a) + c.g * a + 127) / 255);
  p[2] = std::uint8_t((p[2] * (255 - a) + c.b * a + 127) / 255);
}

}  // namespace

struct Font::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

Font::Font(const std::string& path, int pixel_size) : impl_(std::make_unique<Impl>()) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(path, "font file not found (the default is fonts-dejavu-core's)");
  if (FT_Init_FreeType(&impl_->library)) throw Error(path, "FreeType failed to start");
  if (FT_New_Face(impl_->library, path.c_str(), 0, &impl_->face))
    throw Error(path, "not a font FreeType can read (TrueType/OpenType), or unreadable");
  if (FT_Set_Pixel_Sizes(impl_->face, 0, FT_UInt(std::max(pixel_size, 1))))
    throw Error(path, "the font has no size " + std::to_string(pixel_size) + " px");
}

Font::~Font() = default;

int Font::ascent() const { return int(impl_->face->size->metrics.ascender >> 6); }

int Font::width(const std::string& utf8) const {
  long w = 0;
  for (unsigned cp : code_points(utf8))
    if (!FT_Load_Char(impl_->face, cp, FT_LOAD_DEFAULT)) w += impl_->face->glyph->advance.x >> 6;
  return int(w);
}

void Font::draw(Image& image, const std::string& utf8, int x, int y, Rgb colour, Rgb halo) const {
  FT_Face f = impl_->face;
  // Two passes: the halo (each glyph's coverage spread by one pixel), then the text over it.
  for (int pass = 0; pass < 2; ++pass) {
    long pen = x;
    for (unsigned cp : code_points(utf8)) {
      if (FT_Load_Char(f, cp, FT_LOAD_RENDER)) continue;
      const FT_Bitmap& b = f->glyph->bitmap;
      const int left = int(pen) + f->glyph->bitmap_left, top = y - f->glyph->bitmap_top;
      for (unsigned r = 0; r < b.rows; ++r)
        for (unsigned c = 0; c < b.width; ++c) {
          const int a = b.buffer[r * b.pitch + c];
          if (a == 0) continue;
          if (pass == 0) {
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) blend(image, left + int(c) + dx, top + int(r) + dy, halo, a * 3 / 4);
          } else {
            blend(image, left + int(c), top + int(r), colour, a);
          }
        }
      pen += f->glyph->advance.x >> 6;
    }
  }
}

}  // namespace voxel::overlay
