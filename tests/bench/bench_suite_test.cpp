// The benchmark suite's own machinery (app/bench_*.cpp): the error measures, the Pareto front,
// the generated docs block and its markers, and the suite's bad-input errors. The figures
// themselves come from `voxel bench --suite` (docs/accuracy.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <tuple>

#include "bench_common.hpp"
#include "bench_docs.hpp"
#include "bench_suite.hpp"
#include "bench_trade.hpp"
#include "temp_dir.hpp"
#include "test_terrain.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/quality_json.hpp"

using namespace voxel;
using nlohmann::json;

namespace {

RenderOutput solid(int w, int h, std::uint8_t v, float depth) {
  RenderOutput o;
  o.image = Image(w, h);
  std::fill(o.image.rgb.begin(), o.image.rgb.end(), v);
  o.depth = DepthImage(w, h);
  std::fill(o.depth.depth.begin(), o.depth.depth.end(), depth);
  return o;
}

json row(const std::string& label, double ms, double mae) {
  return {{"family", "preset"}, {"label", label}, {"ms", ms}, {"mae", mae}};
}

// A row of the trade table on the Pareto front, with the knobs of `q`.
json pareto_row(const std::string& label, double ms, double mae, const Quality& q) {
  json v = row(label, ms, mae);
  v.update({{"knobs", quality_json(q)}, {"psnr", 40}, {"depth_off_share", 0}, {"pareto", true}});
  return v;
}

// A results.json whose trade part is the one view (the suite's two sizes, one repetition).
json trade_results(const json& view) {
  return {
      {"machine", {{"date", "d"}, {"cpu", "c"}, {"cores", 2}, {"mem_total_kib", 0}, {"compiler", "g"}, {"note", "n"}}},
      {"seconds", 1},
      {"skipped", json::array()},
      {"trade",
       {{"views", json::array({view})}, {"sizes", {{"error", {480, 270}}, {"large", {1280, 720}}}}, {"reps", 1}}}};
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(BenchSuite, ErrorMeasuresOfKnownImages) {
  RenderOutput ref = solid(4, 2, 100, 10.0f), img = solid(4, 2, 110, 10.05f);
  bench::ImageError e = bench::compare(img, ref);
  EXPECT_DOUBLE_EQ(e.mae, 10.0);
  EXPECT_NEAR(e.psnr, 20 * std::log10(255.0 / 10.0), 1e-9);
  EXPECT_DOUBLE_EQ(e.depth_off_share, 0.0);  // 0.5 % off: within 1 %
  img.depth.depth[0] = 10.2f;                // 2 % off
  img.depth.depth[1] = INFINITY;             // sky where the reference has ground
  e = bench::compare(img, ref);
  EXPECT_DOUBLE_EQ(e.depth_off_share, 2.0 / 8.0);
  EXPECT_DOUBLE_EQ(bench::compare(ref, ref).psnr, 99.0);
  EXPECT_THROW(bench::compare(solid(2, 2, 0, 1), ref), Error);
}

TEST(BenchSuite, ParetoFrontKeepsOnlyTheUndominated) {
  json rows = json::array({row("a", 1, 5), row("b", 2, 3), row("c", 3, 4), row("d", 4, 1), row("e", 2, 3)});
  bench::mark_pareto(rows);
  EXPECT_TRUE(rows[0]["pareto"].get<bool>());
  EXPECT_TRUE(rows[1]["pareto"].get<bool>());   // ties with e: neither dominates the other
  EXPECT_FALSE(rows[2]["pareto"].get<bool>());  // b is faster and closer
  EXPECT_TRUE(rows[3]["pareto"].get<bool>());
  EXPECT_TRUE(rows[4]["pareto"].get<bool>());
}

TEST(BenchSuite, VariantsWithTheSameImageAreOnePointOnTheFront) {
  // f draws c's pixels faster (timing noise): it does not push c off the front; d still does.
  json rows = json::array({row("c", 3, 4), row("f", 2.5, 4), row("d", 2, 3)});
  rows[0]["image"] = rows[1]["image"] = "17";
  rows[2]["image"] = "18";
  bench::mark_pareto(rows);
  EXPECT_FALSE(rows[0]["pareto"].get<bool>());  // d is faster and closer
  rows[2]["mae"] = 5.0;                         // d no longer closer
  bench::mark_pareto(rows);
  EXPECT_TRUE(rows[0]["pareto"].get<bool>());
  EXPECT_TRUE(rows[1]["pareto"].get<bool>());
  rows[1]["image"] = "19";  // a different image as close and faster does push c off
  bench::mark_pareto(rows);
  EXPECT_FALSE(rows[0]["pareto"].get<bool>());
}

TEST(BenchSuite, VariantsCoverEveryKnobAndThePresets) {
  std::set<std::string> families;
  for (const auto& v : bench::trade_variants()) families.insert(v.family);
  for (const char* f :
       {"preset", "classic", "step_growth", "step_min", "sampling", "supersample", "lod_bias", "span_interpolation"})
    EXPECT_TRUE(families.count(f)) << f;
}

// The presets' knobs as docs/accuracy.md lists them, from the knobs results.json records.
TEST(BenchSuite, PresetTableStatesTheStepAsTheSweepTakesIt) {
  json variants = json::array();
  for (const char* name : {"fast", "reference"}) variants.push_back(pareto_row(name, 1, 0, quality_preset(name)));
  const json results = trade_results({{"title", "t"}, {"variants", variants}});
  const std::string md = bench::results_markdown(results);
  EXPECT_NE(md.find("| fast | nearest, step max(1, 0.015 d), 1x1, spans flat projected 0.25 step on, lod bias 1 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| reference | exact march + Illinois false position, double, 3x3 samples, level 0 |"),
            std::string::npos)
      << md;
}

// The tolerance curve (issue 28): per view a sweep of tolerances, and the docs say whether at the
// time of `classic` and of `fast` a tolerance has lower MAE.
TEST(BenchSuite, CurveTableComparesATolerancePointAtThePresetsTime) {
  const json curve = json::array({{{"tolerance", 0.5}, {"ms", 5.0}, {"mae", 1.0}, {"psnr", 40}},
                                  {{"tolerance", 2}, {"ms", 3.0}, {"mae", 2.0}, {"psnr", 35}},
                                  {{"tolerance", 8}, {"ms", 1.5}, {"mae", 4.0}, {"psnr", 30}}});
  EXPECT_EQ(bench::best_curve_point_within(curve, 1.0), nullptr);
  EXPECT_EQ((*bench::best_curve_point_within(curve, 3.5))["tolerance"], 2);
  EXPECT_EQ((*bench::best_curve_point_within(curve, 9))["tolerance"], 0.5);
  json variants = json::array();
  for (auto [name, ms, mae] : {std::tuple{"fast", 2.0, 4.5}, std::tuple{"classic", 4.0, 1.5}}) {
    json v = pareto_row(name, ms, mae, quality_preset("fast"));
    if (std::string(name) == "classic") v["family"] = "classic";
    variants.push_back(v);
  }
  const json results = trade_results({{"title", "t"},
                                      {"variants", variants},
                                      {"curve", curve},
                                      {"curve_knobs", quality_json(bench::tolerance_base())}});
  const std::string md = bench::results_markdown(results);
  EXPECT_NE(md.find("| t | 0.5: 5.0 / 1.00, 2: 3.0 / 2.00, 8: 1.5 / 4.00 | 2 px: MAE 2.00 vs 1.50 (not lower) | 8 px: "
                    "MAE 4.00 vs 4.50 (lower) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("beats `classic` at its time on 0 of 1 views, `fast` on 1 of 1"), std::string::npos) << md;
}

// Two curves (flat and blended spans, issue 28): each listed after its name, the comparison naming
// the curve of the point it took, the header each base's knobs.
TEST(BenchSuite, CurveTableNamesEachCurveByItsSpans) {
  const json curve = json::array({{{"tolerance", 1}, {"spans", "flat"}, {"ms", 1.8}, {"mae", 4.0}, {"psnr", 30}},
                                  {{"tolerance", 8}, {"spans", "flat"}, {"ms", 1.0}, {"mae", 5.0}, {"psnr", 28}},
                                  {{"tolerance", 1}, {"spans", "blended"}, {"ms", 3.5}, {"mae", 1.0}, {"psnr", 40}}});
  json variants = json::array();
  for (auto [name, ms, mae] : {std::tuple{"fast", 2.0, 4.5}, std::tuple{"classic", 4.0, 1.5}}) {
    json v = pareto_row(name, ms, mae, quality_preset("fast"));
    if (std::string(name) == "classic") v["family"] = "classic";
    variants.push_back(v);
  }
  json bases = json::array();
  for (const auto& b : bench::curve_bases()) bases.push_back({{"spans", b.spans}, {"knobs", quality_json(b.quality)}});
  const json results = trade_results({{"title", "t"},
                                      {"variants", variants},
                                      {"curve", curve},
                                      {"curve_knobs", quality_json(bench::tolerance_base())},
                                      {"curve_bases", bases}});
  const std::string md = bench::results_markdown(results);
  EXPECT_NE(md.find("| t | flat: 1: 1.8 / 4.00, 8: 1.0 / 5.00; blended: 1: 3.5 / 1.00 | blended 1 px: MAE 1.00 vs "
                    "1.50 (lower) | flat 1 px: MAE 4.00 vs 4.50 (lower) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("### Tolerance curves (flat: nearest"), std::string::npos) << md;
  EXPECT_NE(md.find("; blended: nearest"), std::string::npos) << md;
}

// The random views (issue 28): a seed gives the same views, over the fixed views' terrains in
// turn, within the stated ranges; the docs count the dominated views of both sets.
TEST(BenchSuite, RandomViewsComeFromTheSeedOverEveryTerrain) {
  const std::shared_ptr<Terrain> hills = test::hills_terrain(256, true);
  const std::shared_ptr<Terrain> flat = test::flat_terrain(128, 128, 40, false);
  std::vector<bench::SceneView> fixed = {{"h", "hills", hills, Camera{.distance = 700}, {}},
                                         {"h2", "hills 2", hills, Camera{.distance = 10}, {}},
                                         {"f", "flat", flat, Camera{.distance = 300}, {}}};
  const auto a = bench::random_views(fixed, 7, 5), b = bench::random_views(fixed, 7, 5);
  const auto c = bench::random_views(fixed, 8, 5);
  ASSERT_EQ(a.size(), 5u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].terrain, k % 2 ? flat : hills) << k;  // each terrain's first view, in turn
    EXPECT_EQ(a[k].camera.distance, k % 2 ? 300 : 700) << k;
    EXPECT_EQ(a[k].camera.x, b[k].camera.x);
    EXPECT_EQ(a[k].camera.heading_deg, b[k].camera.heading_deg);
    EXPECT_NE(a[k].camera.x, c[k].camera.x);
    const TerrainInfo& info = a[k].terrain->info();
    EXPECT_GE(a[k].camera.x, 0.1 * info.width);
    EXPECT_LE(a[k].camera.y, 0.9 * info.height);
    EXPECT_GE(a[k].camera.pitch_deg, -40);
    EXPECT_LE(a[k].camera.pitch_deg, 0);
    const double agl = a[k].camera.z - terrain_height_cells(*a[k].terrain, a[k].camera.x, a[k].camera.y);
    EXPECT_GE(agl, metres_to_cells(info, 15) - 1e-9);
    EXPECT_LE(agl, metres_to_cells(info, 600) + 1e-9);
  }
  EXPECT_TRUE(bench::random_views({}, 7, 5).empty());

  json variants = json::array();
  for (auto [name, ms, mae] : {std::tuple{"fast", 2.0, 4.5}, std::tuple{"classic", 4.0, 1.5}}) {
    json v = row(name, ms, mae);
    v.update({{"knobs", quality_json(quality_preset("fast"))}, {"psnr", 40}, {"depth_off_share", 0}, {"pareto", true}});
    variants.push_back(v);
  }
  const json curve = json::array({{{"tolerance", 2}, {"ms", 1.9}, {"mae", 1.0}, {"psnr", 40}}});
  const json view = {
      {"title", "t"}, {"variants", variants}, {"curve", curve}, {"curve_knobs", quality_json(bench::tolerance_base())}};
  json random = view;
  random["title"] = "random-00 hills";
  random["camera"] = bench::camera_json(a[0].camera);
  const json results = {
      {"machine", {{"date", "d"}, {"cpu", "c"}, {"cores", 2}, {"mem_total_kib", 0}, {"compiler", "g"}, {"note", "n"}}},
      {"seconds", 1},
      {"skipped", json::array()},
      {"trade",
       {{"views", {view}},
        {"random_seed", 7},
        {"random_views", {random, random}},
        {"sizes", {{"error", {480, 270}}, {"large", {1280, 720}}}},
        {"reps", 1}}}};
  const std::string md = bench::results_markdown(results);
  EXPECT_NE(md.find("random views (seed 7, 2 views"), std::string::npos) << md;
  EXPECT_NE(md.find("| random-00 hills | "), std::string::npos) << md;
  EXPECT_NE(md.find("on 1 of 1 views of the suite and 2 of 2 random views (3 of 3); at `fast`'s time on 1 of 1 and 2 "
                    "of 2 (3 of 3)"),
            std::string::npos)
      << md;
}

TEST(BenchSuite, DocsBlockIsReplacedBetweenWholeLineMarkersOnly) {
  test::TempDir root;
  std::filesystem::create_directories(root.path() / "docs");
  const std::string doc = root / "docs/accuracy.md";
  {
    std::ofstream o(doc);
    o << "# T\nprose quoting `<!-- bench:begin -->` inline\n<!-- bench:begin -->\nold table\n<!-- bench:end "
         "-->\ntail\n";
  }
  json results = {{"machine", bench::machine_json()}, {"seconds", 1.5}, {"skipped", json::array({"C1W: absent"})}};
  bench::update_docs(root.path(), root.path(), results);
  const std::string text = read(doc);
  EXPECT_EQ(text.find("old table"), std::string::npos);
  EXPECT_NE(text.find("prose quoting `<!-- bench:begin -->` inline"), std::string::npos);
  EXPECT_NE(text.find("skipped: C1W: absent"), std::string::npos);
  EXPECT_NE(text.find("\ntail\n"), std::string::npos);
  // Without markers: an error naming the file, and the file untouched.
  { std::ofstream(doc) << "no markers\n"; }
  try {
    bench::update_docs(root.path(), root.path(), results);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), doc);
  }
  EXPECT_EQ(read(doc), "no markers\n");
}

TEST(BenchSuite, BadPartsAndOutFolderAreNamed) {
  SuiteOptions o;
  o.parts = "trade,bogus";
  try {
    run_bench_suite(o);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "--parts");
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
  }
  o.parts = "scaling";
  o.out_dir = "/proc/voxel-bench-cannot-be-here";
  try {
    run_bench_suite(o);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "--out");
  }
}
