// Drawing the geometry (overlay.hpp): white strokes with a dark edge, sized from the image's
// height so that a thumbnail and a poster look alike.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "font.hpp"
#include "voxel/core/angles.hpp"
#include "voxel/overlay/overlay.hpp"

namespace voxel::overlay {
namespace {

constexpr Rgb kInk{255, 255, 255}, kEdge{20, 20, 20};

void put(Image& image, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  std::uint8_t* p = &image.rgb[(std::size_t(y) * image.width + x) * 3];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

void fill_rect(Image& image, int x0, int y0, int x1, int y1, Rgb c) {  // [x0, x1) x [y0, y1)
  for (int y = std::max(y0, 0); y < std::min(y1, image.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, image.width); ++x) put(image, x, y, c);
}

// A segment `half` pixels either side of its centre line (pixel centres within the distance).
void line(Image& image, double x0, double y0, double x1, double y1, double half, Rgb c) {
  const int lo_x = int(std::floor(std::min(x0, x1) - half)), hi_x = int(std::ceil(std::max(x0, x1) + half));
  const int lo_y = int(std::floor(std::min(y0, y1) - half)), hi_y = int(std::ceil(std::max(y0, y1) + half));
  const double vx = x1 - x0, vy = y1 - y0, len2 = vx * vx + vy * vy;
  for (int y = std::max(lo_y, 0); y <= std::min(hi_y, image.height - 1); ++y)
    for (int x = std::max(lo_x, 0); x <= std::min(hi_x, image.width - 1); ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = len2 > 0 ? std::clamp((px * vx + py * vy) / len2, 0.0, 1.0) : 0.0;
      if (std::hypot(px - t * vx, py - t * vy) <= half) put(image, x, y, c);
    }
}

void triangle(Image& image, const double (&p)[3][2], Rgb c) {
  const double lo_x = std::min({p[0][0], p[1][0], p[2][0]}), hi_x = std::max({p[0][0], p[1][0], p[2][0]});
  const double lo_y = std::min({p[0][1], p[1][1], p[2][1]}), hi_y = std::max({p[0][1], p[1][1], p[2][1]});
  auto side = [&](int a, int b, double x, double y) {
    return (p[b][0] - p[a][0]) * (y - p[a][1]) - (p[b][1] - p[a][1]) * (x - p[a][0]);
  };
  for (int y = std::max(int(lo_y), 0); y <= std::min(int(hi_y) + 1, image.height - 1); ++y)
    for (int x = std::max(int(lo_x), 0); x <= std::min(int(hi_x) + 1, image.width - 1); ++x) {
      const double s0 = side(0, 1, x + 0.5, y + 0.5), s1 = side(1, 2, x + 0.5, y + 0.5),
                   s2 = side(2, 0, x + 0.5, y + 0.5);
      if ((s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0)) put(image, x, y, c);
    }
}

std::string length_text(double metres) {
  char t[32];
  if (metres >= 1000)
    std::snprintf(t, sizeof t, "%g km", metres / 1000);
  else
    std::snprintf(t, sizeof t, "%g m", metres);
  return t;
}

void draw_label(Image& image, const Font& font, const PlacedLabel& l, int unit) {
  const double leader = 3.0 * unit;
  const double top = l.row - leader;
  line(image, l.column, l.row, l.column, top, 1.5, kEdge);
  line(image, l.column, l.row, l.column, top, 0.6, kInk);
  line(image, l.column - 2.5, l.row, l.column + 2.5, l.row, 2.5, kEdge);  // the point itself
  line(image, l.column - 1, l.row, l.column + 1, l.row, 1.2, kInk);
  const int w = font.width(l.text);
  const int x = std::clamp(int(std::lround(l.column)) - w / 2, 2, std::max(2, image.width - w - 2));
  const int baseline = std::max(int(std::lround(top)) - 2, font.ascent() + 2);
  font.draw(image, l.text, x, baseline, kInk, kEdge);
}

}  // namespace

void check_font(const std::string& path) { (void)Font(path, 12); }

void draw(Image& image, const Geometry& g, const Spec& spec) {
  if (!spec.any() || image.width <= 0 || image.height <= 0) return;
  // One unit: the labels' text height, 1/32 of the image's height (12 px at 384 rows, at least 9).
  const int unit = std::max(9, image.height / 32);
  const Font font(spec.font, unit);
  for (const PlacedLabel& l : g.labels)
    if (l.visible) draw_label(image, font, l, unit);
  if (!spec.title.empty()) {
    const Font big(spec.font, unit * 3 / 2);
    const int w = big.width(spec.title);
    big.draw(image, spec.title, std::max(2, (image.width - w) / 2), big.ascent() + unit / 2, kInk, kEdge);
  }
  if (g.scale_bar) {
    // Bottom left: the bar's left end at one unit from the edges; its length rounded to pixels.
    const int x0 = unit, len = int(std::lround(g.scale_bar->pixels));
    const int y1 = image.height - unit, y0 = y1 - std::max(3, unit / 3);
    fill_rect(image, x0 - 1, y0 - 1, x0 + len + 1, y1 + 1, kEdge);
    fill_rect(image, x0, y0, x0 + len, y1, kInk);
    font.draw(image, length_text(g.scale_bar->metres), x0, y0 - unit / 2, kInk, kEdge);
  }
  if (g.north_deg) {
    // Top right: an arrow of three units about its centre, "N" at its tip.
    const double r = 1.5 * unit, cx = image.width - 2.0 * unit, cy = (spec.title.empty() ? 2.0 : 3.5) * unit + r;
    const double a = radians(*g.north_deg), ux = std::sin(a), uy = -std::cos(a);  // up, turned clockwise
    const double tip[2] = {cx + ux * r, cy + uy * r}, tail[2] = {cx - ux * r, cy - uy * r};
    const double wing = 0.45 * r;
    const double head[3][2] = {{tip[0], tip[1]}, {cx - uy * wing, cy + ux * wing}, {cx + uy * wing, cy - ux * wing}};
    line(image, tail[0], tail[1], cx, cy, 2.5, kEdge);
    line(image, tail[0], tail[1], cx, cy, 1.2, kInk);
    const double edge[3][2] = {{tip[0] + ux * 1.5, tip[1] + uy * 1.5},
                               {head[1][0] - uy * 1.5 - ux, head[1][1] + ux * 1.5 - uy},
                               {head[2][0] + uy * 1.5 - ux, head[2][1] - ux * 1.5 - uy}};
    triangle(image, edge, kEdge);
    triangle(image, head, kInk);
    const int nw = font.width("N");
    font.draw(image, "N", int(std::lround(tip[0] + ux * unit * 0.9 - nw / 2.0)),
              int(std::lround(tip[1] + uy * unit * 0.9 + font.ascent() / 2.0)), kInk, kEdge);
  }
}

}  // namespace voxel::overlay
