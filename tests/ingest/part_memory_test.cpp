// A part's peak memory grows with the DEM's width as docs/scale.md measured (issue 27: at most
// 1 GiB for a 100 000-sample-wide part): the peak RSS (/usr/bin/time) of one part at two widths.
#include <iostream>

#include "partition_support.hpp"

namespace {

using namespace ingest_test;
using voxel::test::run_command;

class PartitionMemory : public Scratch {
 protected:
  // Peak RSS in KiB of part 0 of 2 of a w x 512 DEM (tile 256: one strip of 256 rows and a halo).
  long part_peak_kib(int w) {
    const std::string dem = path("dem" + std::to_string(w) + ".tif");
    write_dem(dem, w, 512, {500000, 10, 0, 7000000, 0, -10}, "EPSG:32633",
              [](int i, int j) { return 300 + 200 * std::sin(i * 0.01) * std::cos(j * 0.013); });
    const std::string step = "timeout 120 " + quoted(VOXEL_BINARY) + " ingest " + quoted(dem) + " --out " +
                             quoted(path("ds" + std::to_string(w))) + " --parts 2 --tile 256";
    auto [rc, text] = run_command(step + " --plan");
    EXPECT_EQ(rc, 0) << text;
    auto [prc, ptext] = run_command("/usr/bin/time -f '%M' " + step + " --part 0 -q");
    EXPECT_EQ(prc, 0) << ptext;
    return std::atol(ptext.substr(ptext.find_last_of('\n', ptext.size() - 2) + 1).c_str());
  }
};

TEST_F(PartitionMemory, PeakGrowsWithTheWidthAsMeasured) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the figure is the Release build's: ASan's redzones and quarantine add their own growth (15.3 KiB a "
                  "column measured)";
#endif
  if (!fs::exists("/usr/bin/time")) GTEST_SKIP() << "/usr/bin/time absent (Debian's time: scripts/deps.sh)";
  const int narrow = 4096, wide = 20480;
  const long a = part_peak_kib(narrow), b = part_peak_kib(wide);
  const double kib_per_column = double(b - a) / (wide - narrow);
  // docs/scale.md: 4.8 KiB a column at tile 256 (19 bytes a sample of the strip's 256 rows), from
  // parts 25 308 and 101 232 wide; at these widths 4.5-6.1 quiet or beside two busy loops, 6.3 or
  // 8.6 while the tail was copied (7 bytes a sample, twice) and 12.0 before level 0 stopped
  // copying the strips. 7.5 fails if a copy of the strip comes back; below 2 it measured nothing.
  std::cout << "part peak " << a << " KiB at " << narrow << " columns, " << b << " KiB at " << wide << ": "
            << kib_per_column << " KiB a column\n";
  EXPECT_LT(kib_per_column, 7.5) << a << " KiB at " << narrow << " columns, " << b << " KiB at " << wide;
  EXPECT_GT(kib_per_column, 2.0) << a << " KiB at " << narrow << " columns, " << b << " KiB at " << wide;
}

}  // namespace
