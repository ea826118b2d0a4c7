#pragma once
// The second stage of the strip pipeline: a thread of its own pushes strips into a PyramidWriter
// (their level-0 tiles, the coarser levels, every PNG and texel-store write) while the caller
// reads, shades and colours the next strip, so that neither stage waits for the other's serial
// steps (docs/ingest.md, "The timeline"). One strip is handed over at a time and the pushes run in
// the order given, so the dataset's bytes are those of pushing on the caller. Memory: at most one
// strip being pushed beside the one being made (7 bytes a sample of its rows).
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "grid.hpp"
#include "pyramid_writer.hpp"

namespace voxel::ingest_detail {

class PyramidFeeder {
 public:
  explicit PyramidFeeder(PyramidWriter& pyramid);
  // Waits for the strip being pushed (an error it threw is lost only if the caller is unwinding).
  ~PyramidFeeder();
  PyramidFeeder(const PyramidFeeder&) = delete;
  PyramidFeeder& operator=(const PyramidFeeder&) = delete;
  // Waits until the previous strip is pushed (rethrowing its error), then hands this one over.
  void push_level0(Raster<float> z, RgbRaster rgb);
  // Waits until every strip is pushed; rethrows the first error.
  void finish();

 private:
  void run();
  void wait_idle(std::unique_lock<std::mutex>& lock);
  PyramidWriter& pyramid_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::pair<Raster<float>, RgbRaster>> next_;  // handed over, not yet taken
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts once the state above exists
};

}  // namespace voxel::ingest_detail
