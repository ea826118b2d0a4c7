#pragma once
// The options of `voxel ingest` as flags: registered on a CLI11 command and turned into the
// library's IngestOptions. The CLI (cli_ingest.cpp) and the Python module's voxel.ingest() both
// take them from here, so that the two accept the same options with the same checks.
#include <CLI/CLI.hpp>
#include <string>

#include "voxel/ingest/ingest.hpp"

namespace voxel {

struct IngestFlags {
  IngestOptions o;
  std::string hillshade = "horn", color = "auto", lod = "max", nodata_as = "void", resampling = "bilinear";
  std::string resolution;  // dem, imagery or METRES
  double cell_size = 0;

  // The DEM positional, --out (required) and every option of the dataset; not the CLI's own
  // (--json, --progress, the partition steps).
  void add_to(CLI::App& cmd);
  // The options `cmd` (parsed, with add_to's flags) gave; throws Error("--resolution") for a
  // resolution that is not dem, imagery or a number.
  IngestOptions options(const CLI::App& cmd) const;
};

}  // namespace voxel
