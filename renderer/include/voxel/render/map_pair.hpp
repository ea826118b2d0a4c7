#pragma once
// Classic map pairs (a colour PNG and a height PNG, as the Comanche maps ship) as a periodic
// one-tile-per-level terrain, with mip levels built in memory (2x2 area mean).
//
// Heights: 8-bit grey values v become codes v * 256 with scale 1/256 m, so that height maps
// smaller than their colour map by an integer factor n can be scaled up bilinearly (as the
// classic web demo's canvas does) without rounding away the fractions. One cell is one metre.
#include <functional>
#include <memory>
#include <string>

#include "voxel/render/terrain.hpp"

namespace voxel {

using NoticeFn = std::function<void(const std::string&)>;

// Parses "COLOR.png:HEIGHT.png" (throws Error naming --map when malformed).
std::pair<std::string, std::string> split_map_argument(const std::string& arg);

// Opens a pair. Sizes must be equal or differ by one integer factor on both axes; the smaller map
// is scaled up (heights bilinear, colours nearest) and `notice` is told so.
std::shared_ptr<Terrain> open_map_pair(const std::string& color_png, const std::string& height_png,
                                       const NoticeFn& notice = {});

// A terrain built from arrays in memory (tests, generated demo maps). `heights` are codes with the
// given scale/offset; colours row-major. Periodic or not as asked.
std::shared_ptr<Terrain> make_memory_terrain(int width, int height, std::vector<std::uint16_t> codes,
                                             std::vector<Rgb> colors, double scale, double offset, bool periodic,
                                             const std::string& name = "memory");

}  // namespace voxel
