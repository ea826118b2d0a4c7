// The fast stores' disk budget (see tile_store.hpp): one count for the process, of the bytes the
// level files it opened take on disk (st_blocks), kept by SlotFile.
#include "store_disk_budget.hpp"

#include <mutex>

namespace voxel {
namespace {

struct Budget {
  std::mutex mutex;
  std::uint64_t limit = 0;  // 0: unbounded
  std::uint64_t used = 0;
  bool full_reported = false;
  std::function<void(const std::string&)> on_full;
};

Budget& budget() {
  static Budget* b = new Budget;  // never destroyed: stores may write during static destruction
  return *b;
}

}  // namespace

void set_store_disk_budget(std::uint64_t bytes, std::function<void(const std::string&)> on_full) {
  Budget& b = budget();
  std::lock_guard lock(b.mutex);
  b.limit = bytes;
  b.full_reported = false;
  b.on_full = std::move(on_full);
}

std::uint64_t store_disk_used() {
  Budget& b = budget();
  std::lock_guard lock(b.mutex);
  return b.used;
}

void store_disk_change(std::int64_t delta) {
  Budget& b = budget();
  std::lock_guard lock(b.mutex);
  b.used = delta < 0 && std::uint64_t(-delta) > b.used ? 0 : b.used + std::uint64_t(delta);
}

bool store_disk_room(std::uint64_t bytes, const std::string& path) {
  std::function<void(const std::string&)> report;
  std::string message;
  {
    Budget& b = budget();
    std::lock_guard lock(b.mutex);
    if (b.limit == 0 || b.used + bytes <= b.limit) {
      b.used += bytes;  // reserved until the caller gives it back (store_disk_change)
      return true;
    }
    if (b.full_reported || !b.on_full) return false;
    b.full_reported = true;
    report = b.on_full;
    message = "tile store full: " + std::to_string(b.used >> 20) +
              " MiB of the budget tile_store_mb = " + std::to_string(b.limit >> 20) +
              " used; tiles are no longer stored (renders decode them), first refused: " + path;
  }
  report(message);  // outside the lock: the logger takes its own
  return false;
}

}  // namespace voxel
