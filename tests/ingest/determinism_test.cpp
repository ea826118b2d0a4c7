// Two runs of the real `voxel` executable over the same input write the same dataset, byte for
// byte (sha256 of every file; the texel store's after its header, which names the manifest's
// inode). Longyearbyen `--periodic --bits 8` is the case whose height tiles differed between any
// two runs (ISA-L's isal_zstream::hist_bits left unset: a stack-dependent match window); the
// default options go beside it.
#include "partition_support.hpp"

namespace {

using namespace ingest_test;
using voxel::test::run_command;

class IngestDeterminism : public Scratch {
 protected:
  // The dataset's file hashes after one ingest of `args` into `name`.
  std::string ingest(const std::string& args, const std::string& name) {
    auto [rc, text] =
        run_command("timeout 120 " + quoted(VOXEL_BINARY) + " ingest " + args + " --out " + quoted(path(name)) + " -q");
    EXPECT_EQ(rc, 0) << text;
    return file_hashes(path(name));
  }
};

TEST_F(IngestDeterminism, TwoRunsWriteTheSameBytes) {
  const std::string dem = shared_geotiff("longyearbyen_DEM_1995.tif");
  SKIP_WITHOUT_SHARED(dem);
  for (const std::string options : {"--periodic --bits 8", ""}) {
    const std::string args = quoted(dem) + " " + options;
    const std::string a = ingest(args, "a"), b = ingest(args, "b");
    EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 40) << options;  // 6 x 4 tiles at level 0, both kinds
    EXPECT_EQ(a, b) << "voxel ingest " << options;
    std::filesystem::remove_all(path("a"));
    std::filesystem::remove_all(path("b"));
  }
}

}  // namespace
