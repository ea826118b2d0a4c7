// Ingests a DEM and its imagery into a dataset with the installed voxel::ingest (as `voxel ingest
// DEM --imagery IMG --out DIR`), then opens the folder holding it with voxel::server (no socket).
// Usage: ingest_dem DEM.tif IMAGERY.tif DATASETS_DIR NAME
#include <cstdio>
#include <exception>

#include "voxel/flyover/flyover.hpp"
#include "voxel/ingest/ingest.hpp"
#include "voxel/server/server.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s DEM.tif IMAGERY.tif DATASETS_DIR NAME\n", argv[0]);
    return 2;
  }
  try {
    voxel::IngestOptions options;
    options.dem = argv[1];
    options.imagery = {argv[2]};
    options.out = std::string(argv[3]) + "/" + argv[4];
    voxel::ingest(options);
    voxel::ServerConfig config;
    config.port = 0;
    config.datasets = argv[3];
    const voxel::RenderServer server(config, nullptr);
    const voxel::FrameRange frames = voxel::parse_frame_range("0-9", 10);  // voxel::flyover
    std::printf("%s: %zu routes, frames %d-%d\n", options.out.c_str(), server.routes().size(), frames.first,
                frames.last);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ingest_dem: %s\n", e.what());
    return 1;
  }
  return 0;
}
