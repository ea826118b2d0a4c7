#pragma once
// Writing a dataset of docs/design.md (contract) to disk: the tiles go to a temporary folder beside
// the target, renamed into place by commit(), so an interrupted writer never leaves a half dataset
// under the real name. Ingest is the only writer of datasets; the renderer reads them
// (voxel/render/dataset.hpp).
#include <memory>
#include <string>

#include "voxel/codec/png.hpp"
#include "voxel/core/image.hpp"
#include "voxel/render/dataset.hpp"
#include "voxel/render/texel_store_writer.hpp"

namespace voxel {

// Writes a dataset: construct, write every tile of every level, then commit().
// Destroying the writer without commit() removes the temporary folder.
class DatasetWriter {
 public:
  // Fails (Error naming `target_dir`) if the target exists and !overwrite, or its parent is not writable.
  DatasetWriter(std::string target_dir, Manifest manifest, bool overwrite);
  // Writes into `staging_dir` (an existing folder beside the target that several writers fill in
  // turn: the partitioned ingest), which stays when the writer is destroyed without commit().
  DatasetWriter(std::string target_dir, Manifest manifest, bool overwrite, std::string staging_dir);
  ~DatasetWriter();
  DatasetWriter(const DatasetWriter&) = delete;
  DatasetWriter& operator=(const DatasetWriter&) = delete;

  const std::string& temp_dir() const { return temp_dir_; }
  // Tile PNG encoding: by default ISA-L at level 1 with one filter per tile (codec's `filtered`):
  // tiles are decoded once into the store, so their size matters less than the time to write
  // them (docs/ingest.md, "Where ingest time goes").
  void set_png_options(const codec::PngOptions& options) { png_ = options; }
  // From now on every tile is also packed into the dataset's texel store (texel_store_writer.hpp),
  // under the height codes of `elevation` (the manifest as it will be committed: scale, offset,
  // nodata), so that the dataset's first views read no PNG.
  void write_texel_store(const Manifest& elevation);
  // heights: bits as in the manifest; colors: RGB. Both must be the tile's expected size.
  // Thread-safe for distinct tiles.
  void write_tile(int level, int tx, int ty, const GreyImage& heights, const Image& colors);
  // Writes an extra file (relative path) into the dataset, e.g. "level0.vrt".
  void write_file(const std::string& relative_path, const std::string& content);
  // Writes manifest.json (with `manifest` possibly updated) and renames the folder into place.
  void commit(const Manifest& final_manifest);

 private:
  std::string target_, temp_dir_;
  Manifest manifest_;
  bool overwrite_, committed_ = false, keep_ = false;
  codec::PngOptions png_{codec::PngEncoder::filtered, 1, 1, {}};
  std::unique_ptr<TexelStoreWriter> texels_;
};

}  // namespace voxel
