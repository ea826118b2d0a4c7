// A server on datasets just ingested and on datasets of many tiles (issue 27): its first views read
// the store ingest wrote and decode no PNG (counted in /metrics), and opening a dataset touches no
// tile folder, whatever its number of tiles (counted with inotify: opens and reads of every folder).
#include <gtest/gtest.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "server_test_support.hpp"
#include "voxel/ingest/dataset_writer.hpp"
#include "voxel/ingest/ingest.hpp"

namespace {

namespace fs = std::filesystem;

// A sample of /metrics ("name" or "name{labels}"); -1 when absent.
double metric(const std::string& text, const std::string& series) {
  std::smatch m;
  const std::regex re("(^|\n)" + std::regex_replace(series, std::regex(R"([{}])"), R"(\$&)") + " ([0-9.e+-]+)");
  return std::regex_search(text, m, re) ? std::stod(m[2]) : -1;
}

struct Counts {
  double png = 0, texels = 0;
};

Counts read_counts(httplib::Client& c) {
  auto r = c.Get("/metrics");
  EXPECT_TRUE(r && r->status == 200);
  if (!r) return {};
  return {metric(r->body, "voxel_tile_png_decodes_total"),
          metric(r->body, "voxel_tile_store_reads_total{store=\"texels\"}")};
}

// The first view, then views of parts the server has not seen (other places, other headings).
const std::vector<std::string> kViews = {"x=666&y=492&heading=0",    "x=150&y=150&heading=135",
                                         "x=1200&y=850&heading=300", "x=250&y=880&heading=45",
                                         "x=1250&y=120&heading=220", "x=666&y=492&heading=180"};

std::string view_url(const std::string& dataset, const std::string& at) {
  return "/v1/render?dataset=" + dataset + "&" + at +
         "&alt=300&alt_ref=agl&pitch=-10&width=640&height=360&distance=1500&quality=fast&format=png";
}

void ingest_longyearbyen(const std::string& out) {
  voxel::IngestOptions o;
  o.dem = std::string(VOXEL_SOURCE_DIR) + "/data/longyearbyen_DEM_1995.tif";
  o.out = out;
  voxel::ingest(o);
}

TEST(ServerScale, FreshServerFirstViewsDecodeNoPng) {
  voxel::test::TempDir dir;
  fs::create_directories(dir / "datasets");
  ingest_longyearbyen(dir / "datasets/lyb");
  // The control: the same DEM ingested without a store, which the server fills by decoding.
  ::setenv("VOXEL_TILE_STORE", "off", 1);
  ingest_longyearbyen(dir / "datasets/nostore");
  ::unsetenv("VOXEL_TILE_STORE");
  ASSERT_TRUE(fs::exists(dir / "datasets/lyb/.tilestore/L0.texels"));
  ASSERT_FALSE(fs::exists(dir / "datasets/nostore/.tilestore"));

  voxel::test::LiveServer live(voxel::test::test_config(dir / "datasets"));
  auto c = live.client();
  const Counts start = read_counts(c);
  ASSERT_GE(start.png, 0) << "no voxel_tile_png_decodes_total in /metrics";
  ASSERT_GE(start.texels, 0) << "no voxel_tile_store_reads_total{store=\"texels\"} in /metrics";
  double before = start.texels;
  int views_reading_the_store = 0;
  for (const std::string& at : kViews) {
    auto r = c.Get(view_url("lyb", at));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << at << ": " << r->body;
    const Counts now = read_counts(c);
    EXPECT_EQ(now.png, start.png) << at << ": a fresh server's view decoded PNG tiles";
    views_reading_the_store += now.texels > before;
    before = now.texels;
  }
  // Every view but the last (the first one's place, turned round) reaches tiles not read before.
  EXPECT_GE(views_reading_the_store, int(kViews.size()) - 1);

  // Without the ingest's store the same first view decodes: the counter counts.
  const Counts mid = read_counts(c);
  auto r = c.Get(view_url("nostore", kViews[0]));
  ASSERT_TRUE(r && r->status == 200);
  EXPECT_GT(read_counts(c).png, mid.png);
}

// Watches folders with inotify and counts the events in each (opens, reads, listings, writes).
class FolderWatch {
 public:
  FolderWatch() : fd_(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {}
  ~FolderWatch() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  void watch(const std::string& folder) {
    const int wd = ::inotify_add_watch(fd_, folder.c_str(), IN_ALL_EVENTS);
    ASSERT_GE(wd, 0) << folder;
    names_[wd] = folder;
  }
  // Events since the last call, by watched folder (the folder itself or an entry of it).
  std::map<std::string, int> take() {
    std::map<std::string, int> counts;
    alignas(inotify_event) char buf[65536];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) break;
      for (ssize_t at = 0; at < n;) {
        const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
        if (auto it = names_.find(e->wd); it != names_.end()) ++counts[it->second];
        at += ssize_t(sizeof(inotify_event) + e->len);
      }
    }
    return counts;
  }

 private:
  int fd_;
  std::map<int, std::string> names_;
};

// A dataset of tiles_x x tiles_y tiles of 16 samples, one level, of which the first `written` (row
// by row) are written with DatasetWriter: the rest are never read here, so the big one is cheap.
void write_sparse_dataset(const std::string& dir, int tiles_x, int tiles_y, int written) {
  constexpr int kTile = 16;
  voxel::Manifest m;
  m.width = tiles_x * kTile;
  m.height = tiles_y * kTile;
  m.tile_size = kTile;
  m.levels = 1;
  m.scale = 0.1;
  m.max_m = 100;
  voxel::DatasetWriter writer(dir, m, true);
  voxel::GreyImage heights{.width = kTile, .height = kTile, .bits = 16};
  heights.value.assign(std::size_t(kTile) * kTile, 500);
  voxel::Image colors(kTile, kTile);
  for (int i = 0; i < written; ++i) writer.write_tile(0, i % tiles_x, i / tiles_x, heights, colors);
  writer.commit(m);
}

TEST(ServerScale, OpeningADatasetOf100000TilesTouchesNoTileFolder) {
  voxel::test::TempDir dir;
  fs::create_directories(dir / "datasets");
  // 100 tiles, all written; 100 000 tiles, of which 2000 are on disk (a listing would meet them).
  write_sparse_dataset(dir / "datasets/small", 10, 10, 100);
  write_sparse_dataset(dir / "datasets/big", 400, 250, 2000);
  voxel::test::LiveServer live(voxel::test::test_config(dir / "datasets"));
  auto c = live.client();
  FolderWatch w;
  ASSERT_TRUE(w.ok());
  const std::vector<std::string> tile_folders = {"L0", "L0/height", "L0/color"};
  for (const char* name : {"small", "big"}) {
    w.watch(dir / ("datasets/" + std::string(name)));
    for (const std::string& f : tile_folders) w.watch(dir / ("datasets/" + std::string(name) + "/" + f));
  }
  std::map<std::string, std::map<std::string, int>> seen;  // dataset -> folder -> events
  for (const char* name : {"small", "big"}) {
    auto r = c.Get(std::string("/v1/datasets/") + name);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    seen[name] = w.take();
  }
  for (const char* name : {"small", "big"}) {
    const std::string root = dir / ("datasets/" + std::string(name));
    EXPECT_GT(seen[name][root], 0) << name << ": the manifest's reads were not seen (is inotify counting?)";
    for (const std::string& f : tile_folders)
      EXPECT_EQ(seen[name][root + "/" + f], 0) << name << ": opening the dataset touched " << f;
  }
  EXPECT_EQ(seen["big"][dir / "datasets/big"], seen["small"][dir / "datasets/small"])
      << "opening the dataset of 100 000 tiles cost other file events than the one of 100";
  // The dataset works: a view reads its written tiles (after the counts above).
  auto r = c.Get("/v1/render?dataset=big&x=300&y=40&alt=30&pitch=-60&distance=30&width=64&height=36&quality=fast");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
}

}  // namespace
