#include "pyramid_feeder.hpp"

namespace voxel::ingest_detail {

PyramidFeeder::PyramidFeeder(PyramidWriter& pyramid) : pyramid_(pyramid), thread_([this] { run(); }) {}

PyramidFeeder::~PyramidFeeder() {
  {
    std::unique_lock lock(mutex_);
    wait_idle(lock);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void PyramidFeeder::wait_idle(std::unique_lock<std::mutex>& lock) {
  changed_.wait(lock, [&] { return !busy_ && !next_; });
}

void PyramidFeeder::push_level0(Raster<float> z, RgbRaster rgb) {
  {
    std::unique_lock lock(mutex_);
    wait_idle(lock);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    next_.emplace(std::move(z), std::move(rgb));
  }
  changed_.notify_all();
}

void PyramidFeeder::finish() {
  std::unique_lock lock(mutex_);
  wait_idle(lock);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void PyramidFeeder::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || next_; });
    if (!next_) return;  // stopped with nothing left
    auto strip = std::move(*next_);
    next_.reset();
    busy_ = true;
    lock.unlock();
    std::exception_ptr error;
    try {
      if (!error_) pyramid_.push_level0(std::move(strip.first), std::move(strip.second));
    } catch (...) {
      error = std::current_exception();
    }
    strip = {};  // its rows released before the next strip is taken
    lock.lock();
    if (error && !error_) error_ = error;
    busy_ = false;
    changed_.notify_all();
  }
}

}  // namespace voxel::ingest_detail
