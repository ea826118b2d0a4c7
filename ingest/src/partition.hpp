#pragma once
// The files of a partitioned ingest (docs/scale.md), in the staging folder `.<name>.parts/`
// beside the target: the dataset's own files as the parts and the finish write them, and
// `.plan/` with plan.json (the options, what the global pass found), the enclosed voids' runs,
// per part `part-K.json` (written last, by rename: the part is done) and `tail-K.bin` (the rows
// of the pyramid's split level the part passes to the finish), and the parts' work rasters.
#include <string>

#include <nlohmann/json.hpp>

#include "voxel/ingest/ingest.hpp"

namespace voxel::ingest_detail {

// Every option that shapes the dataset, keyed by its flag ("DEM", "--imagery", "--bits", ...);
// --out names the folder, --force and --config (credentials, endpoints) may differ per machine.
nlohmann::json options_signature(const IngestOptions& o);

// Throws Error naming the first flag whose value differs between the plan's and `given`.
void check_same_options(const nlohmann::json& planned, const nlohmann::json& given);

// The staging folder of `out`: `<parent>/.<name>.parts`.
std::string staging_dir(const std::string& out);

}  // namespace voxel::ingest_detail
