// The partitioned ingest on a real Slurm cluster (docs/scale.md): slurm_array.sh starts munged,
// slurmctld and slurmd on 127.0.0.1 (one node, two CPUs), runs docker/slurm/'s array over the
// parts of a plan and the finish as a dependent job; the dataset equals the one-process ingest's
// byte for byte (sha256 of every file).
#include "partition_support.hpp"

namespace {

using namespace ingest_test;
using voxel::test::run_command;

class Slurm : public Scratch {};

TEST_F(Slurm, ArrayOfPartsMakesTheOneProcessDatasetByteForByte) {
  SKIP_WITHOUT_SHARED(shared_geotiff("olinda_L7_ETMs.tif"));
  const std::string dem = path("voids.tif");
  write_dem_with_voids(dem);
  const std::string options = voids_imagery_shadows_options();
  const std::string args = quoted(dem) + " " + options;
  const std::string voxel = "timeout 120 " + quoted(VOXEL_BINARY) + " ingest ";
  auto [rc, text] = run_command(voxel + args + " --out " + quoted(path("whole")));
  ASSERT_EQ(rc, 0) << text;
  const std::string whole = file_hashes(path("whole"));
  ASSERT_GT(std::count(whole.begin(), whole.end(), '\n'), 100);

  // Three parts on two CPUs: two run at once, the third when one ends.
  const std::string out = path("slurm");
  auto [prc, ptext] = run_command(voxel + args + " --out " + quoted(out) + " --parts 3 --plan");
  ASSERT_EQ(prc, 0) << ptext;
  const std::string script = std::string(VOXEL_SOURCE_DIR) + "/tests/ingest/slurm_array.sh";
  auto [src, stext] = run_command("timeout 300 bash " + quoted(script) + " " +
                                  quoted(std::string(VOXEL_SOURCE_DIR) + "/docker/slurm/ingest-array.sbatch") + " " +
                                  quoted(VOXEL_BINARY) + " " + quoted(dem) + " " + quoted(out) + " 3 " + options);
  if (src == 77) GTEST_SKIP() << stext;
  ASSERT_EQ(src, 0) << stext;
  EXPECT_NE(stext.find("3 parts and the finish completed"), std::string::npos) << stext;
  EXPECT_FALSE(fs::exists(path(".slurm.parts")));
  EXPECT_EQ(file_hashes(out), whole);
  expect_store_current(out);
}

}  // namespace
