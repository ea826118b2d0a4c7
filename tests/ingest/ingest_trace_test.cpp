// VOXEL_INGEST_TRACE=FILE: `voxel ingest` writes its timeline (docs/ingest.md, "The timeline"),
// one span a line: thread, start, end, phase, index, the thread's CPU seconds in it.
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "ingest_test_support.hpp"

namespace {

using namespace ingest_test;

class IngestTrace : public Scratch {};

TEST_F(IngestTrace, EveryPhaseOfAnIngestIsASpanOfTheTimeline) {
  const std::string dem = path("dem.tif"), trace = path("trace.tsv");
  // 100 x 70 samples in tiles of 32: 4 x 3 level-0 tiles, levels 0..2 (12 + 4 + 1 tiles).
  write_dem(dem, 100, 70, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633", [](int i, int j) { return 3 * i - j; });
  ::setenv("VOXEL_INGEST_TRACE", trace.c_str(), 1);
  const int rc =
      run_command(std::string("'") + VOXEL_BINARY + "' ingest '" + dem + "' --out '" + path("ds") + "' --tile 32 -q");
  ::unsetenv("VOXEL_INGEST_TRACE");
  ASSERT_EQ(rc, 0);
  std::ifstream in(trace);
  ASSERT_TRUE(in) << trace;
  std::map<std::string, int> spans;
  std::set<int> threads;
  double last_end = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    int thread = -1, index = -2;
    double start = -1, end = -1, cpu = -1;
    std::string phase;
    ASSERT_TRUE(fields >> thread >> start >> end) << line;
    fields.ignore(1);  // the tab before the phase, which has spaces
    ASSERT_TRUE(std::getline(fields, phase, '\t') && fields >> index >> cpu) << line;
    EXPECT_GE(start, 0) << line;
    EXPECT_LE(start, end) << line;
    EXPECT_GE(index, -1) << line;
    EXPECT_GE(cpu, 0) << line;
    EXPECT_LE(cpu, end - start + 0.01) << line;  // a thread runs no longer than the span lasts (clock steps)
    ++spans[phase];
    threads.insert(thread);
    last_end = std::max(last_end, end);
  }
  EXPECT_TRUE(threads.count(0));
  EXPECT_GT(last_end, 0);
  for (const char* phase : {"open", "materialise", "gdal read", "strips", "hillshade", "colour", "describe and commit"})
    EXPECT_GE(spans[phase], 1) << phase;
  // One span per tile and file: 17 tiles over the three levels.
  EXPECT_EQ(spans["png heights"], 17);
  EXPECT_EQ(spans["png colours"], 17);
  EXPECT_EQ(spans["texel store"], 17);
  // Three strips of 32 rows (the last one 6), each read once from the DEM and pushed once.
  EXPECT_EQ(spans["gdal read"], 3);
  EXPECT_EQ(spans["pyramid"], 3);
}

}  // namespace
