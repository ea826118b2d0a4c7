// Streaming a ZIP of rendered frames with libarchive: each frame is rendered, encoded and written
// as its own entry before the next is rendered, so memory stays at one frame whatever the count.
// Entries are stored (PNG is already deflated); fixed timestamps keep equal requests byte-equal
// apart from frames.json's render times.
#include <archive.h>
#include <archive_entry.h>

#include <memory>

#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"

namespace voxel {

namespace {

constexpr std::time_t kEntryTime = 1577836800;  // 2020-01-01T00:00:00Z

// Once the sink has given up (`gone`), the callback swallows what libarchive still writes instead
// of failing: a writer that failed (archive_write_fail, which the old code called here) is freed by
// libarchive 3.6 without closing, and that leaks its 64 KiB block buffer (libarchive #1568, fixed
// upstream by PR #2729). Freed normally, the writer closes, flushes into the void and frees it all.
struct SinkState {
  const std::function<bool(const void*, std::size_t)>* sink;
  bool gone = false;
};

la_ssize_t write_callback(struct archive*, void* client, const void* buffer, size_t length) {
  auto* state = static_cast<SinkState*>(client);
  if (!state->gone && !(*state->sink)(buffer, length)) state->gone = true;
  return la_ssize_t(length);
}

struct ArchiveDeleter {
  void operator()(struct archive* a) const { archive_write_free(a); }
};

void check(struct archive* a, int status, const SinkState& state, const std::string& what) {
  if (state.gone) throw Error("zip", "aborted by the sink (client gone) while writing " + what);
  if (status >= ARCHIVE_WARN) return;
  const char* msg = archive_error_string(a);
  throw Error("zip", "libarchive failed writing " + what + ": " + (msg ? msg : "unknown error"));
}

void add_entry(struct archive* a, const std::string& name, const void* data, std::size_t size, const SinkState& state) {
  std::unique_ptr<archive_entry, decltype(&archive_entry_free)> entry(archive_entry_new(), archive_entry_free);
  archive_entry_set_pathname(entry.get(), name.c_str());
  archive_entry_set_size(entry.get(), la_int64_t(size));
  archive_entry_set_filetype(entry.get(), AE_IFREG);
  archive_entry_set_perm(entry.get(), 0644);
  archive_entry_set_mtime(entry.get(), kEntryTime, 0);
  check(a, archive_write_header(a, entry.get()), state, name);
  const la_ssize_t written = archive_write_data(a, data, size);
  if (written < 0 || std::size_t(written) != size) check(a, ARCHIVE_FATAL, state, name);
  check(a, archive_write_finish_entry(a), state, name);
}

}  // namespace

void write_flyover_zip(const FlyoverPlan& plan, const Terrain& terrain, FrameRange range,
                       const std::function<bool(const void* data, std::size_t size)>& sink,
                       const FlyoverFrameOptions& frame_options) {
  range = resolve_frame_range(range, int(plan.frames.size()));
  SinkState state{&sink};
  std::unique_ptr<struct archive, ArchiveDeleter> a(archive_write_new());
  if (!a) throw Error("zip", "libarchive could not allocate a writer");
  archive_write_set_format_zip(a.get());
  check(a.get(), archive_write_set_options(a.get(), "zip:compression=store"), state, "options");
  archive_write_set_bytes_per_block(a.get(), 64 * 1024);
  archive_write_set_bytes_in_last_block(a.get(), 1);  // no padding after the central directory
  check(a.get(), archive_write_open(a.get(), &state, nullptr, write_callback, nullptr), state, "the stream");

  std::vector<int> indices;
  std::vector<FrameRecord> records;
  for (int k = range.first; k <= range.last; ++k) {
    // A zero-length write before each frame lets the sink stop the work (client gone) before a
    // frame is rendered rather than at the next 64 KiB block, which may be frames away.
    static const char kNone = 0;
    if (!sink(&kNone, 0)) {
      state.gone = true;  // freeing the writer then flushes nothing into the sink
      throw Error("zip", "aborted by the sink (client gone) before frame " + std::to_string(k));
    }
    RenderOutput out;
    try {
      out = render_flyover_frame(plan, terrain, k, frame_options);
    } catch (const RenderCancelled&) {
      state.gone = true;  // a cut stream: no central directory makes it look whole
      throw;
    }
    const std::vector<std::uint8_t> png = codec::encode_png(out.image, flyover_frame_png(plan, k));
    add_entry(a.get(), flyover_frame_name(k), png.data(), png.size(), state);
    indices.push_back(k);
    records.push_back(frame_record(out));
  }
  const std::string frames = flyover_frames_json(plan, indices, records).dump(1) + "\n";
  add_entry(a.get(), "frames.json", frames.data(), frames.size(), state);
  check(a.get(), archive_write_close(a.get()), state, "the central directory");
}

}  // namespace voxel
