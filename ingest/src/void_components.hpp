#pragma once
// Which voids valid data encloses, found in two streaming passes over the rows, in memory bounded
// by the width (the whole-grid bit mask it replaces grew with the height).
//
// A void sample is enclosed when its 4-connected void component touches no edge sample of the
// raster (enclosed_voids.hpp states the rule). Forward pass (add_row, top to bottom): each row's
// void runs are joined to the previous row's components (a union-find over one row's runs), which
// gives every run the status "touches an edge within rows 0..r" of its component restricted to
// those rows; each row's runs, their component within the row and the components' statuses go to
// a file. Backward pass (finish, bottom to top): a component of row r that overlaps a run of row
// r + 1 belongs to that run's whole component (any path from it into the rows below passes
// through such an overlap), so it takes that run's final status; one that overlaps none is whole
// already and keeps its forward status. The enclosed runs of every row go to `enclosed.runs`
// (EnclosedRuns reads them back for a window of rows).
// Disk: about 12 bytes per void run and 16 bytes per row.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "enclosed_voids.hpp"

namespace voxel::ingest_detail {

struct Run {
  std::int32_t c0, c1;  // columns [c0, c1], inclusive
};

class VoidComponents {
 public:
  // Files go into `dir` (which must exist).
  VoidComponents(int width, int height, std::string dir);
  ~VoidComponents();
  VoidComponents(const VoidComponents&) = delete;
  VoidComponents& operator=(const VoidComponents&) = delete;
  // Row r (rows in order 0..height-1) of `width` heights, voids NaN.
  void add_row(int r, const float* z);
  // After the last row: the backward pass; writes the enclosed runs and returns how many samples
  // they hold. The forward file is removed.
  std::int64_t finish();

 private:
  int width_, height_, next_row_ = 0;
  std::string dir_;
  std::FILE* forward_ = nullptr;
  std::FILE* forward_index_ = nullptr;
  std::uint64_t forward_bytes_ = 0;
  std::vector<Run> prev_runs_;
  std::vector<std::uint32_t> prev_class_;  // per previous-row run: its component within that row
  std::vector<std::uint8_t> prev_status_;  // per component of the previous row: 1 = touches an edge
};

// The enclosed runs that VoidComponents::finish wrote to `dir`, read back by rows.
class EnclosedRuns {
 public:
  EnclosedRuns(std::string dir, int width, int height);
  // The mask of rows [r0, r1) (clamped to the grid).
  EnclosedVoids window(int r0, int r1) const;

 private:
  std::string dir_;
  int width_, height_;
};

}  // namespace voxel::ingest_detail
