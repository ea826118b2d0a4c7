// --periodic: the map tiles seamlessly; the wrap seam is no rougher than the interior.
#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

class Periodic : public Scratch {};

// Mean |second difference| along x at the two wrap columns and over the interior columns.
struct Roughness {
  double seam = 0, interior = 0, seam_step = 0, max_interior_step = 0;
};

Roughness roughness_x(const GdalGrid& g) {
  Roughness r;
  auto at = [&](int i, int j) { return g.at((i + g.w) % g.w, j); };
  long n_int = 0;
  for (int j = 0; j < g.h; ++j) {
    for (int i = 0; i < g.w; ++i) {
      const double d2 = std::abs(at(i - 1, j) - 2 * at(i, j) + at(i + 1, j));
      if (i == 0 || i == g.w - 1)
        r.seam += d2;
      else if (i > 1 && i < g.w - 2) {
        r.interior += d2;
        ++n_int;
        r.max_interior_step = std::max(r.max_interior_step, std::abs(at(i + 1, j) - at(i, j)));
      }
    }
    r.seam_step = std::max(r.seam_step, std::abs(at(0, j) - at(g.w - 1, j)));
  }
  r.seam /= 2.0 * g.h;
  r.interior /= double(n_int);
  return r;
}

GdalGrid transpose(const GdalGrid& g) {
  GdalGrid t;
  t.w = g.h;
  t.h = g.w;
  t.v.resize(g.v.size());
  for (int j = 0; j < g.h; ++j)
    for (int i = 0; i < g.w; ++i) t.v[std::size_t(i) * t.w + j] = g.at(i, j);
  return t;
}

TEST_F(Periodic, SeamIsNoRougherThanTheInterior) {
  // A terrain that does not tile: a slope plus bumps of incommensurate periods.
  const std::string dem = path("hills.tif");
  write_dem(dem, 160, 120, {0, 10, 0, 0, 0, -10}, "EPSG:32633", [](int i, int j) {
    return 300 + 1.5 * i - 0.8 * j + 40 * std::sin(i * 0.13) * std::cos(j * 0.09) + 15 * std::sin(0.31 * (i + j));
  });
  voxel::IngestOptions o{.dem = dem, .out = path("plain")};
  voxel::ingest(o);
  o.out = path("periodic");
  o.periodic = true;
  voxel::ingest(o);
  DatasetReader plain(path("plain")), periodic(path("periodic"));
  EXPECT_FALSE(plain.m.periodic);
  EXPECT_TRUE(periodic.m.periodic);

  for (bool along_y : {false, true}) {
    auto hp = periodic.heights0(), h0 = plain.heights0();
    if (along_y) {
      hp = transpose(hp);
      h0 = transpose(h0);
    }
    const Roughness before = roughness_x(h0), after = roughness_x(hp);
    std::printf(
        "[ periodic %s ] seam roughness %.2f -> %.2f m (interior %.2f m), seam step %.1f -> %.1f m (interior max %.1f "
        "m)\n",
        along_y ? "y" : "x", before.seam, after.seam, after.interior, before.seam_step, after.seam_step,
        after.max_interior_step);
    EXPECT_GT(before.seam, 5 * before.interior);  // without --periodic the wrap is a cliff
    EXPECT_LE(after.seam, 1.5 * after.interior);
    EXPECT_LE(after.seam_step, after.max_interior_step);
  }
  // The shade wraps too: the colour across the seam is as smooth as inside.
  const auto c = periodic.color0(0);
  double seam = 0, inner = 0;
  for (int j = 0; j < c.h; ++j) {
    seam += std::abs(c.at(0, j) - c.at(c.w - 1, j));
    inner += std::abs(c.at(c.w / 2, j) - c.at(c.w / 2 - 1, j));
  }
  EXPECT_LE(seam, 2.0 * inner + c.h);
}

}  // namespace
