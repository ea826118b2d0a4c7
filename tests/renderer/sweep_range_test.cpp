// The sweep's numbers stay in range for every camera validate() accepts: positions far outside a
// non-periodic map (x = 1e12, beyond the 32.32 fixed-point range), fields of view so narrow that F
// overflows or so wide that a ground line spans 1e12 samples, on a single-tile map and on a tiled
// terrain. Run under -fsanitize=undefined,float-cast-overflow (VOXEL_SANITIZE) these fail on any
// out-of-range conversion; in every build they check that each pixel is sky or terrain colour.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "test_terrain.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/render.hpp"

using namespace voxel;
using namespace voxel::test;

namespace {

// A non-periodic terrain of one level in 32 x 32 tiles (the sweep's tiled reader), flat at
// height 10 in kGround.
class TiledFlat final : public Terrain {
 public:
  TiledFlat() {
    info_.name = "tiled-flat";
    info_.width = 200;
    info_.height = 150;
    info_.tile_size = 32;
    info_.levels = 1;
    info_.max_m = info_.min_m = 10;
  }
  const TerrainInfo& info() const override { return info_; }
  std::shared_ptr<const Tile> tile(int level, int tx, int ty) const override {
    auto t = std::make_shared<Tile>();
    t->w = std::min(32, info_.level_width(level) - tx * 32);
    t->h = std::min(32, info_.level_height(level) - ty * 32);
    t->code.assign(std::size_t(t->w) * t->h, 10);
    t->color.assign(t->code.size(), kGround);
    return t;
  }

 private:
  TerrainInfo info_;
};

std::vector<Quality> every_sweep_quality() {
  std::vector<Quality> qs;
  for (const char* name : {"fast", "balanced", "high"}) {
    qs.push_back(quality_preset(name));
  }
  Quality ref = quality_preset("reference");
  ref.supersample = 1;
  qs.push_back(ref);
  return qs;
}

// Every pixel is sky or ground colour (fogless, so nothing in between but blends of the two);
// every depth finite and positive or +infinity.
void expect_clean(const RenderOutput& out, const std::string& what) {
  for (std::size_t i = 0; i < out.image.rgb.size(); i += 3) {
    const Rgb c{out.image.rgb[i], out.image.rgb[i + 1], out.image.rgb[i + 2]};
    // A blend a sky + (1 - a) ground, as n x n samples per pixel make at an edge: each channel
    // within rounding of the fraction the blue channel (the widest apart) gives.
    const double a = double(c.b - kGround.b) / (kSky.b - kGround.b);
    auto blended = [&](int channel, int sky, int ground) {
      return std::abs(channel - (a * sky + (1 - a) * ground)) <= 1;
    };
    const bool blend = a >= 0 && a <= 1 && blended(c.r, kSky.r, kGround.r) && blended(c.g, kSky.g, kGround.g);
    ASSERT_TRUE(c == kSky || c == kGround || blend)
        << what << " pixel " << i / 3 << " is " << int(c.r) << "," << int(c.g) << "," << int(c.b);
  }
  for (float d : out.depth.depth) ASSERT_TRUE(std::isinf(d) || (d > 0 && std::isfinite(d))) << what;
}

RenderOutput render_with_depth(const Terrain& t, const Camera& c, const Quality& q) {
  Scene scene{.sky_flat = kSky};
  RenderOptions o;
  o.want_depth = true;
  return render(t, c, scene, q, o);
}

}  // namespace

TEST(SweepRange, FarOutsideANonPeriodicMapEveryPresetRendersSky) {
  const auto single = flat_terrain(64, 64, 10, false);
  const TiledFlat tiled;
  for (const Terrain* t : std::vector<const Terrain*>{single.get(), &tiled})
    for (double x : {1e12, -1e12, 3e9, -3e9})
      for (const Quality& q : every_sweep_quality()) {
        Camera c{.x = x, .y = 20, .z = 50, .pitch_deg = -20, .width = 24, .height = 16};
        c.distance = 1e7;  // the limit: still far short of the map
        const RenderOutput out = render_with_depth(*t, c, q);
        std::ostringstream what_s;
        what_s << t->info().name << " x " << x << " " << q.name;
        const std::string what = what_s.str();
        expect_clean(out, what);
        for (float d : out.depth.depth) ASSERT_TRUE(std::isinf(d)) << what;
      }
}

// From 5e6 cells east, looking west over the whole draw distance: the ground lines reach the map,
// each column step crosses ~1e4 cells, and the map shows up at most as a sliver at the horizon.
TEST(SweepRange, LookingAtANonPeriodicMapFromFarAwayStaysClean) {
  const auto single = flat_terrain(64, 64, 10, false);
  const TiledFlat tiled;
  for (const Terrain* t : std::vector<const Terrain*>{single.get(), &tiled})
    for (const Quality& q : every_sweep_quality()) {
      Camera c{.x = 5e6, .y = 30, .z = 11, .heading_deg = 270, .width = 24, .height = 16, .distance = 1e7};
      std::ostringstream what;
      what << t->info().name << " " << q.name;
      expect_clean(render_with_depth(*t, c, q), what.str());
    }
}

// Outside the fov domain [0.1, 179] (fov 1e-320 makes F infinite, 1e-9 about 1e14, 179.9999 a
// ground line 1e7 cells from the camera ~1e13 cells wide) the camera is an Error naming fov. At the
// domain's edges every preset renders, and the flat ground at 10 below the camera at 20 is where
// the closed form puts it: every ray that falls meets it within the draw distance over the map
// (terrain), every ray that rises or stays level is sky.
TEST(SweepRange, ExtremeFieldsOfViewStayInRange) {
  const auto single = flat_terrain(64, 64, 10, false);
  const auto periodic = flat_terrain(64, 64, 10, true);
  const TiledFlat tiled;
  for (const Terrain* t : std::vector<const Terrain*>{single.get(), periodic.get(), &tiled})
    for (double fov : {1e-320, 1e-9, 0.1, 179.0, 179.9999})
      for (double pitch : {0.0, -30.0})
        for (const Quality& q : every_sweep_quality()) {
          Camera c{.x = 32.5,
                   .y = 40.25,
                   .z = 20,
                   .pitch_deg = pitch,
                   .fov_deg = fov,
                   .width = 16,
                   .height = 12,
                   .distance = fov > 90 ? 1e7 : 500};
          std::ostringstream what_s;
          what_s << t->info().name << " fov " << fov << " pitch " << pitch << " " << q.name;
          const std::string what = what_s.str();
          if (fov < 0.1 || fov > 179) {
            try {
              render_with_depth(*t, c, q);
              ADD_FAILURE() << what << ": rendered, but fov is outside [0.1, 179]";
            } catch (const Error& e) {
              EXPECT_EQ(e.subject(), "camera.fov_deg") << what << ": " << e.what();
            }
            continue;
          }
          const RenderOutput out = render_with_depth(*t, c, q);
          expect_clean(out, what);
          const double deg = std::numbers::pi / 180;
          const double F = (c.width / 2.0) / std::tan(fov / 2 * deg), yh = c.height / 2.0 + F * std::tan(pitch * deg);
          int terrain_pixels = 0;
          for (int r = 0; r < c.height; ++r)
            for (int col = 0; col < c.width; ++col) {
              const Rgb px{out.image.pixel(col, r)[0], out.image.pixel(col, r)[1], out.image.pixel(col, r)[2]};
              const double slope = (yh - (r + 0.5)) / F;  // the ray's rise per unit depth
              if (slope >= 0) {
                EXPECT_TRUE(px == kSky) << what << " pixel " << col << "," << r << " looks level or up";
                continue;
              }
              const double d = (10 - c.z) / slope, u = (col + 0.5 - c.width / 2.0) / F;
              // heading 0: f = (0, -1), r = (1, 0). The sweep steps depth by up to a cell near
              // the camera, so on a bounded map the ground counts only where the points at d and
              // two cells deeper are both over it (a span is drawn from a step's own point).
              auto over_map = [&](double depth) {
                const double gx = c.x + depth * u, gy = c.y - depth;
                return gx > 1 && gx < 63 && gy > 1 && gy < 63;
              };
              const bool on_ground = t->info().periodic || (over_map(d) && over_map(d + 2));
              if (d > 2 * c.near && d < 0.9 * c.distance && on_ground) {
                EXPECT_TRUE(px == kGround)
                    << what << " pixel " << col << "," << r << " should meet the ground at d " << d;
                ++terrain_pixels;
              }
            }
          if (pitch < 0 || fov > 90) {
            EXPECT_GT(terrain_pixels, 0) << what;
          }
        }
}
