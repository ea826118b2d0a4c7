// The tolerance over HTTP against a real server on 127.0.0.1: every render response says the
// tolerance it worked to (X-Voxel-Tolerance), as docs/api.md states it; budget_ms chooses one
// from the cost model (voxel/render/budget.hpp) and says which.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "http_fixture.hpp"
#include "support/run_command.hpp"
#include "voxel/render/budget.hpp"

class ToleranceApi : public voxel::test::HttpSuite {};

namespace {

// A view of "hills" without a quality (hills_query names one).
std::string view(const std::string& extra) {
  return "/v1/render?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&width=96&height=64" + extra;
}

}  // namespace

// A preset sweeps every step of its schedule (it skips none: 0), a given tolerance is echoed in
// the shortest decimal that reads back as it, `reference` is exact; the header is exposed to
// scripts as the viewer reads it.
TEST_F(ToleranceApi, EveryRenderSaysTheToleranceItWorkedTo) {
  auto c = client();
  struct Case {
    std::string query, header;
  };
  const Case cases[] = {{view("&quality=fast"), "0"},
                        {view(""), "0"},
                        {view("&quality=fast&tolerance=2.5"), "2.5"},
                        {view("&quality=high&tolerance=0.125"), "0.125"},
                        {view("&format=depth&tolerance=7"), "7"},
                        {view("&quality=reference&fov=30"), "exact"},
                        {view("&quality=reference&fov=30&tolerance=3"), "exact"}};
  for (const Case& k : cases) {
    auto res = c.Get(k.query.c_str());
    ASSERT_TRUE(res) << k.query;
    ASSERT_EQ(res->status, 200) << k.query << ": " << res->body;
    EXPECT_EQ(res->get_header_value("X-Voxel-Tolerance"), k.header) << k.query;
    EXPECT_NE(res->get_header_value("Access-Control-Expose-Headers").find("X-Voxel-Tolerance"), std::string::npos);
  }
}

// budget_ms's domain (the parameter table: (0, 60000] ms) and its two conflicts, each a 400
// naming budget_ms: with tolerance (the budget chooses the tolerance: refused, not one winning)
// and with reference (exact: nothing to choose).
TEST_F(ToleranceApi, BudgetOutsideItsDomainOrWithAToleranceIsRefusedByName) {
  auto c = client();
  for (const char* bad : {"&budget_ms=0", "&budget_ms=-5", "&budget_ms=60001", "&budget_ms=abc", "&budget_ms=nan",
                          "&budget_ms=5&tolerance=2", "&budget_ms=5&quality=reference"}) {
    const std::string q = view(bad);
    voxel::test::expect_json_error(c.Get(q.c_str()), 400, "budget_ms", bad);
  }
}

// A budget's render says the tolerance the cost model chose (on the model's grid, in its range),
// and its ETag is the ETag of that tolerance given outright: same image, same tag.
TEST_F(ToleranceApi, ABudgetsRenderSaysTheToleranceItChose) {
  auto c = client();
  for (int i = 0; i < 4; ++i) {
    auto res = c.Get(view("&quality=fast&budget_ms=3").c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const std::string text = res->get_header_value("X-Voxel-Tolerance");
    const double t = std::stod(text);
    EXPECT_GE(t, voxel::kBudgetMinTolerance) << text;
    EXPECT_LE(t, voxel::kBudgetMaxTolerance) << text;
    EXPECT_DOUBLE_EQ(std::exp2(std::round(8 * std::log2(t)) / 8), t) << text;
    auto same = c.Get(view("&quality=fast&tolerance=" + text).c_str());
    ASSERT_TRUE(same);
    EXPECT_EQ(same->get_header_value("ETag"), res->get_header_value("ETag")) << text;
    EXPECT_EQ(same->body, res->body) << text;
  }
}

// For one state of the model a bigger budget never gets a larger tolerance: after renders of
// this size have fitted it, a budget of 1000 ms asks for the smallest tolerance and one of 0.01
// ms for the largest, and the renders say so.
TEST_F(ToleranceApi, ABiggerBudgetNeverGetsALargerTolerance) {
  auto c = client();
  for (const char* warm : {"&budget_ms=1", "&budget_ms=10"})  // observations at two tolerances
    ASSERT_EQ(c.Get(view(std::string("&width=80&height=60") + warm).c_str())->status, 200);
  auto big = c.Get(view("&width=80&height=60&budget_ms=1000").c_str());
  auto small = c.Get(view("&width=80&height=60&budget_ms=0.01").c_str());
  ASSERT_TRUE(big && small);
  ASSERT_EQ(big->status, 200) << big->body;
  ASSERT_EQ(small->status, 200) << small->body;
  EXPECT_LE(std::stod(big->get_header_value("X-Voxel-Tolerance")),
            std::stod(small->get_header_value("X-Voxel-Tolerance")));
}

// voxel render --budget-ms: out of its domain or with --tolerance, exit 2 naming the flag; a good
// one renders and prints the tolerance it chose.
TEST(ToleranceCli, BudgetFlagsDomainAndConflictsExitTwoNamingTheFlag) {
  voxel::test::TempDir dir;
  const std::string dataset = dir / "hills";
  voxel::test::write_generated_dataset(dataset);
  const std::string base = std::string(VOXEL_BINARY) + " render --dataset " + dataset +
                           " --x 150 --y 190 --alt 150 --width 64 --height 48 --out " + (dir / "v.png");
  for (const char* bad : {" --budget-ms 0", " --budget-ms 1e9", " --budget-ms x", " --budget-ms 5 --tolerance 2",
                          " --budget-ms 5 --quality reference"}) {
    const auto [code, text] = voxel::test::run_command(base + bad);
    EXPECT_EQ(code, 2) << bad << ": " << text;
    EXPECT_NE(text.find("--budget-ms"), std::string::npos) << bad << ": " << text;
  }
  const auto [code, text] = voxel::test::run_command(base + " --budget-ms 5");
  EXPECT_EQ(code, 0) << text;
  EXPECT_NE(text.find("tolerance "), std::string::npos) << text;
}
