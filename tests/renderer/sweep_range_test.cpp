// The sweep's numbers stay in range for every camera validate() accepts: positions far outside a
// non-periodic map (x = 1e12, beyond the 32.32 fixed-point range), fields of view so narrow that F
// overflows or so wide that a ground line spans 1e12 samples, on a single-tile map and on a tiled
// terrain. Run under -fsanitize=undefined,float-cast-overflow (VOXEL_SANITIZE) these fail on any
// out-of-range conversion; in every build they check that each pixel is sky or terrain colour.
#include <gtest/gtest.h>

#include <cmath>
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
    ASSERT_TRUE(c == kSky || c == kGround)
        << what << " pixel " << i / 3 << " is " << int(c.r) << "," << int(c.g) << "," << int(c.b);
  }
  for (float d : out.depth.depth) ASSERT_TRUE(std::isinf(d) || (d > 0 && std::isfinite(d))) << what;
}

RenderOutput render_with_depth(const Terrain& t, const Camera& c, const Quality& q) {
  Scene scene;
  scene.sky_flat = kSky;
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

// fov 1e-320 makes F infinite (W / 2 / tan(~0)); 1e-9 makes it ~1e14; 179.9999 makes a ground
// line 1e7 cells from the camera span ~1e13 cells. Each is accepted by validate() today or is an
// Error naming fov (a stated minimum); it must never be undefined behaviour.
TEST(SweepRange, ExtremeFieldsOfViewStayInRange) {
  const auto single = flat_terrain(64, 64, 10, false);
  const auto periodic = flat_terrain(64, 64, 10, true);
  const TiledFlat tiled;
  for (const Terrain* t : std::vector<const Terrain*>{single.get(), periodic.get(), &tiled})
    for (double fov : {1e-320, 1e-9, 179.9999})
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
          try {
            expect_clean(render_with_depth(*t, c, q), what);
          } catch (const Error& e) {
            EXPECT_EQ(e.subject(), "camera.fov_deg") << what << ": " << e.what();
          }
        }
}
