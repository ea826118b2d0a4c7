// The tolerance over HTTP against a real server on 127.0.0.1: every render response says the
// tolerance it worked to (X-Voxel-Tolerance), as docs/api.md states it; budget_ms chooses one
// from the cost model (voxel/render/budget.hpp) and says which.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <future>
#include <string>
#include <vector>

#include "http_fixture.hpp"
#include "support/run_command.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/budget.hpp"

class ToleranceApi : public voxel::test::HttpSuite {};

namespace {

// A view of "hills" of that size without a quality (hills_query names one).
std::string sized_view(int width, int height, const std::string& extra) {
  return "/v1/render?dataset=hills&x=150&y=190&alt=150&heading=0&pitch=-20&width=" + std::to_string(width) +
         "&height=" + std::to_string(height) + extra;
}
std::string view(const std::string& extra) { return sized_view(96, 64, extra); }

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

// A budget's render says the widest tolerance its paced sweep used (on the model's grid, in its
// range). Its bytes depend on the clock, not on the URL alone: it is not stored (no-store), and its
// ETag is its bytes' own, so equal tags are equal bytes and a different image has another tag.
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
    if (i > 0) {  // the model has a render of this key: it says what it expected (X-Voxel-Predicted-Ms)
      ASSERT_TRUE(res->has_header("X-Voxel-Predicted-Ms"));
      EXPECT_GT(std::stod(res->get_header_value("X-Voxel-Predicted-Ms")), 0);
    }
    EXPECT_EQ(res->get_header_value("Cache-Control"), "no-store");
    const std::string tag = res->get_header_value("ETag");
    EXPECT_EQ(tag.size(), 34u) << tag;  // "<32 hex digits>"
    auto again = c.Get(view("&quality=fast&budget_ms=3").c_str());
    ASSERT_TRUE(again);
    ASSERT_EQ(again->status, 200) << again->body;
    EXPECT_EQ(again->get_header_value("ETag") == tag, again->body == res->body) << text;
    auto other = c.Get(sized_view(97, 64, "&quality=fast&budget_ms=3").c_str());  // another image
    ASSERT_TRUE(other);
    EXPECT_NE(other->get_header_value("ETag"), tag);
  }
}

// For one state of the models a bigger budget never gets a cheaper render: after renders of this
// size have fitted them, the largest budget (60 s) asks for the best preset at the smallest
// tolerance and one of 0.1 us for the cheapest preset, and the renders say so. (1000 ms was not
// enough on a loaded machine: warm 80x60 renders preempted for ~100 ms fitted a model that put
// the smallest tolerance past 1 s.)
TEST_F(ToleranceApi, ABiggerBudgetNeverGetsALargerTolerance) {
  auto c = client();
  for (const char* warm : {"&budget_ms=1", "&budget_ms=10"})  // observations at two tolerances
    ASSERT_EQ(c.Get(sized_view(80, 60, warm).c_str())->status, 200);
  auto big = c.Get(sized_view(80, 60, "&budget_ms=60000").c_str());
  auto small = c.Get(sized_view(80, 60, "&budget_ms=0.0001").c_str());
  ASSERT_TRUE(big && small);
  ASSERT_EQ(big->status, 200) << big->body;
  ASSERT_EQ(small->status, 200) << small->body;
  EXPECT_EQ(big->get_header_value("X-Voxel-Quality"), "high");  // no preset named: the top of the ladder
  EXPECT_EQ(small->get_header_value("X-Voxel-Quality"), "fast");
  EXPECT_EQ(big->get_header_value("X-Voxel-Tolerance"), voxel::number_text(voxel::kBudgetMinTolerance));
  EXPECT_LE(std::stod(big->get_header_value("X-Voxel-Tolerance")),
            std::stod(small->get_header_value("X-Voxel-Tolerance")));
}

// A budget with a preset named keeps it; without one the response names the preset it chose, one
// of the ladder's, and the widest tolerance it used, in the budget's range.
TEST_F(ToleranceApi, WithoutQualityABudgetSaysThePresetItChose) {
  auto c = client();
  auto kept = c.Get(view("&quality=high&budget_ms=0.01").c_str());
  ASSERT_TRUE(kept);
  ASSERT_EQ(kept->status, 200) << kept->body;
  EXPECT_EQ(kept->get_header_value("X-Voxel-Quality"), "high");
  EXPECT_NE(kept->get_header_value("Access-Control-Expose-Headers").find("X-Voxel-Quality"), std::string::npos);
  for (const char* budget : {"&budget_ms=2", "&budget_ms=0.01", "&budget_ms=60000"}) {
    auto res = c.Get(view(budget).c_str());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << budget << ": " << res->body;
    const std::string preset = res->get_header_value("X-Voxel-Quality");
    const auto ladder = voxel::budget_ladder();
    EXPECT_NE(std::find(ladder.begin(), ladder.end(), preset), ladder.end()) << budget << ": " << preset;
    const double t = std::stod(res->get_header_value("X-Voxel-Tolerance"));
    EXPECT_GE(t, voxel::kBudgetMinTolerance) << budget;
    EXPECT_LE(t, voxel::kBudgetMaxTolerance) << budget;
  }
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

namespace {

struct Reply {
  int status = -1;
  std::string tolerance, cache_control;
  std::size_t etags = 0;
};

// Rounds of six 1280x720 `balanced` views sent at once to a server whose interactive lane runs one
// render at a time and queues none, until some request found the lane full (at most five rounds).
std::vector<Reply> saturate(voxel::test::LiveServer& server, bool& lane_was_full) {
  std::vector<Reply> all;
  lane_was_full = false;
  for (int round = 0; round < 5 && !lane_was_full; ++round) {
    std::vector<std::future<Reply>> replies;
    for (int i = 0; i < 6; ++i)
      replies.push_back(std::async(std::launch::async, [&server, i, round] {
        auto c = server.client();
        const std::string q = sized_view(1280, 720, "&quality=balanced&fov=" + std::to_string(70 + i + 6 * round));
        auto r = c.Get(q.c_str());
        if (!r) return Reply{};
        return Reply{r->status, r->get_header_value("X-Voxel-Tolerance"), r->get_header_value("Cache-Control"),
                     r->get_header_value_count("ETag")};
      }));
    for (auto& f : replies) {
      all.push_back(f.get());
      lane_was_full |= all.back().status == 503 || all.back().tolerance == "32";
    }
  }
  return all;
}

voxel::ServerConfig one_lane_slot(const std::string& datasets, bool degrade) {
  auto config = voxel::test::test_config(datasets);
  config.lanes.interactive.max_cost = 1e-3;  // every render is costlier: one at a time
  config.lanes.interactive.max_queued = 0;
  config.lanes.interactive.deadline_ms = 120000;  // not a test of the deadline (sanitizer builds)
  config.degrade = degrade;
  return config;
}

}  // namespace

// degrade: true: with the interactive lane saturated no request is a 503; those the lane had no
// room for are served at 32 px, say so (X-Voxel-Tolerance, Cache-Control: no-store: not the URL's
// image) and are counted (voxel_renders_degraded_total). Without it the same load gets 503s.
TEST(ToleranceDegrade, AFullInteractiveLaneServesCoarserInsteadOf503) {
  voxel::test::TempDir dir;
  voxel::test::write_hills_datasets(dir);
  {
    voxel::test::LiveServer server(one_lane_slot(dir / "datasets", false));
    bool full = false;
    const auto replies = saturate(server, full);
    EXPECT_TRUE(full) << "the lane never filled: no 503 without degrade";
    for (const Reply& r : replies) EXPECT_NE(r.tolerance, "32");
  }
  voxel::test::LiveServer server(one_lane_slot(dir / "datasets", true));
  bool full = false;
  const auto replies = saturate(server, full);
  ASSERT_TRUE(full) << "the lane never filled: nothing degraded";
  int degraded = 0;
  for (const Reply& r : replies) {
    EXPECT_EQ(r.status, 200);
    if (r.tolerance == "32") {
      ++degraded;
      EXPECT_EQ(r.cache_control, "no-store");
      EXPECT_EQ(r.etags, 1);
    } else {
      EXPECT_EQ(r.tolerance, "0");
      EXPECT_NE(r.cache_control, "no-store");
    }
  }
  auto m = server.client().Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_NE(m->body.find("voxel_renders_degraded_total " + std::to_string(degraded)), std::string::npos) << m->body;
  EXPECT_NE(m->body.find("voxel_renders_rejected_total 0"), std::string::npos) << m->body;
}
