#pragma once
// Datasets ingested once per build of the ingest library (its file time and the inputs' are the
// key) into the build tree: ctest runs every test in its own process, and whichever comes first
// ingests; the others use its folder. Needs FLYOVER_TEST_CACHE and FLYOVER_INGEST_LIBRARY.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "voxel/ingest/ingest.hpp"

namespace flyover_test {

// The folder of `o` ingested (o.out is ignored: the cache picks it), named after `name`.
inline std::string cached_ingest(const std::string& name, voxel::IngestOptions o) {
  namespace fs = std::filesystem;
  const auto stamp = [](const std::string& p) {
    return std::to_string(fs::last_write_time(p).time_since_epoch().count());
  };
  std::string key = name + "_" + stamp(FLYOVER_INGEST_LIBRARY) + "_" + stamp(o.dem);
  for (const auto& image : o.imagery) key += "_" + stamp(image);
  const fs::path target = fs::path(FLYOVER_TEST_CACHE) / key;
  if (fs::exists(target / "manifest.json")) return target.string();
  fs::create_directories(target.parent_path());
  const fs::path mine = target.string() + ".part" + std::to_string(::getpid());
  o.out = mine.string();
  o.force = true;
  voxel::ingest(o);
  std::error_code ec;
  fs::rename(mine, target, ec);  // fails when another process won the race: use theirs
  if (ec) fs::remove_all(mine, ec);
  return target.string();
}

}  // namespace flyover_test
