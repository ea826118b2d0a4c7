#include "voxel/ingest/dataset_writer.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "ingest_trace.hpp"
#include "voxel/core/error.hpp"

namespace fs = std::filesystem;

namespace voxel {

using ingest_detail::TraceSpan;

DatasetWriter::DatasetWriter(std::string target_dir, Manifest manifest, bool overwrite)
    : target_(std::move(target_dir)), manifest_(std::move(manifest)), overwrite_(overwrite) {
  fs::path target = fs::absolute(target_);
  if (target.filename().empty()) target = target.parent_path();
  target_ = target.string();
  if (fs::exists(target) && !overwrite_) throw Error(target_, "already exists (use --force to replace it)");
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw Error(target.parent_path().string(), "cannot create the output folder: " + ec.message());
  std::mt19937_64 rng(std::random_device{}() ^ std::uint64_t(::getpid()) ^
                      std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count()));
  // Partial folders of writers that died (SIGKILL, power loss): their pid no longer runs.
  const std::string prefix = "." + target.filename().string() + ".partial-";
  for (const auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string n = entry.path().filename().string();
    if (n.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(n.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), ec);
  }
  char suffix[48];
  std::snprintf(suffix, sizeof suffix, "%ld-%08llx", long(::getpid()),
                static_cast<unsigned long long>(rng() & 0xffffffffu));
  temp_dir_ = (target.parent_path() / (prefix + suffix)).string();
  if (!fs::create_directory(temp_dir_, ec) || ec)
    throw Error(target.parent_path().string(), "cannot write here: " + (ec ? ec.message() : std::string("exists")));
}

DatasetWriter::DatasetWriter(std::string target_dir, Manifest manifest, bool overwrite, std::string staging_dir)
    : target_(std::move(target_dir)),
      temp_dir_(std::move(staging_dir)),
      manifest_(std::move(manifest)),
      overwrite_(overwrite),
      keep_(true) {
  fs::path target = fs::absolute(target_);
  if (target.filename().empty()) target = target.parent_path();
  target_ = target.string();
  if (!fs::is_directory(temp_dir_)) throw Error(temp_dir_, "is not a folder (the staging folder is missing)");
}

DatasetWriter::~DatasetWriter() {
  if (!committed_ && !keep_) {
    std::error_code ec;
    fs::remove_all(temp_dir_, ec);
  }
}

void DatasetWriter::write_tile(int level, int tx, int ty, const GreyImage& heights, const Image& colors) {
  TerrainInfo info = manifest_.info("");
  const int ts = info.tile_size;
  if (level < 0 || level >= info.levels || tx < 0 || ty < 0 || tx >= info.tiles_x(level) || ty >= info.tiles_y(level))
    throw Error(target_, "tile L" + std::to_string(level) + " " + std::to_string(tx) + "_" + std::to_string(ty) +
                             " is outside the dataset");
  const int w = std::min(ts, info.level_width(level) - tx * ts);
  const int h = std::min(ts, info.level_height(level) - ty * ts);
  if (heights.width != w || heights.height != h || colors.width != w || colors.height != h)
    throw Error(target_, "tile L" + std::to_string(level) + " " + std::to_string(tx) + "_" + std::to_string(ty) +
                             " must be " + std::to_string(w) + "x" + std::to_string(h));
  if (heights.bits != manifest_.bits) throw Error(target_, "tile height bits differ from the manifest");
  std::string hp = tile_path(temp_dir_, level, tx, ty, false), cp = tile_path(temp_dir_, level, tx, ty, true);
  std::error_code ec;
  fs::create_directories(fs::path(hp).parent_path(), ec);
  fs::create_directories(fs::path(cp).parent_path(), ec);
  if (ec) throw Error(temp_dir_, "cannot create tile folders: " + ec.message());
  {
    TraceSpan span("png heights");
    codec::write_png(hp, heights, png_);
  }
  {
    TraceSpan span("png colours");
    codec::write_png(cp, colors, png_);
  }
  TraceSpan span("texel store");
  if (texels_) texels_->write(level, tx, ty, heights.value.data(), colors.rgb.data(), w, h);
}

void DatasetWriter::write_texel_store(const Manifest& elevation) {
  texels_ = std::make_unique<TexelStoreWriter>(temp_dir_, elevation.info(""));
  if (!texels_->usable()) texels_.reset();
}

void DatasetWriter::write_file(const std::string& relative_path, const std::string& content) {
  fs::path p = fs::path(temp_dir_) / relative_path;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << content;
  f.flush();
  if (!f) throw Error(p.string(), "write failed (disk full?)");
}

void DatasetWriter::commit(const Manifest& final_manifest) {
  manifest_ = final_manifest;
  // Text from the sources (a CRS name in the DEM's WKT, a file name) need not be UTF-8: bytes that
  // are not are written as U+FFFD, so that the manifest is valid JSON (the fuzzer's find: a DEM
  // whose CRS name is binary took the whole ingest down at its last step).
  write_file("manifest.json", manifest_.to_json().dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  if (texels_) texels_->finish();  // names the manifest just written
  std::error_code ec;
  std::string old;
  if (fs::exists(target_)) {
    if (!overwrite_) throw Error(target_, "already exists (use --force to replace it)");
    old = temp_dir_ + ".old";
    fs::rename(target_, old, ec);
    if (ec) throw Error(target_, "cannot move the old dataset aside: " + ec.message());
  }
  fs::rename(temp_dir_, target_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);
    throw Error(target_, "cannot rename the finished dataset into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace voxel
