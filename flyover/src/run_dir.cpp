// Rendering a plan into a folder with resume.
//
// A frame on disk is kept when the record of an earlier run says it was rendered with the same
// frame hash and its PNG is there with the right size. Records: frames.json (written at the end
// of a run) and .flyover-progress.jsonl, one line appended right after each frame's PNG is
// renamed into place, so an interrupted run loses at most the frame being rendered.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <set>
#include <system_error>

#include "voxel/codec/png.hpp"
#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"
#include "voxel/render/png.hpp"

namespace voxel {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kProgressLog = ".flyover-progress.jsonl";

struct Record {
  std::string hash;
  FrameRecord frame;
};

json warnings_or_null(const FrameRecord& r) { return r.warnings ? json(*r.warnings) : json(); }

// index -> record, from frames.json then the progress log (later lines win). Unreadable or
// malformed records are ignored: the frames they describe are simply rendered again.
std::map<int, Record> read_records(const fs::path& dir) {
  std::map<int, Record> out;
  auto take = [&](const json& f) {
    if (!f.is_object() || !f.contains("index") || !f["index"].is_number_integer() || !f.contains("hash") ||
        !f["hash"].is_string())
      return;
    if (f.contains("file") && f["file"].is_null()) return;  // listed for its pose only: no PNG was written
    Record r{f["hash"].get<std::string>(), {}};
    if (f.contains("render_ms") && f["render_ms"].is_number()) r.frame.render_ms = f["render_ms"].get<double>();
    if (f.contains("warnings") && f["warnings"].is_array()) {
      std::vector<std::string> w;
      for (const auto& x : f["warnings"])
        if (x.is_string()) w.push_back(x.get<std::string>());
      r.frame.warnings = std::move(w);
    }
    out[f["index"].get<int>()] = r;
  };
  std::ifstream frames(dir / "frames.json");
  if (frames) {
    try {
      const json j = json::parse(frames);
      if (j.contains("frames") && j["frames"].is_array())
        for (const auto& f : j["frames"]) take(f);
    } catch (const json::exception&) {
    }
  }
  std::ifstream log(dir / kProgressLog);
  std::string line;
  while (std::getline(log, line)) {
    try {
      take(json::parse(line));
    } catch (const json::exception&) {  // a line cut short by the interruption
    }
  }
  return out;
}

bool frame_on_disk(const fs::path& file, const Camera& c) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  try {
    const PngHeader h = read_png_header(file.string());
    return h.width == c.width && h.height == c.height;
  } catch (const Error&) {
    return false;
  }
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) throw Error(path.string(), "cannot be written");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path.string(), "cannot be renamed into place: " + ec.message());
}

}  // namespace

FlyoverRunResult run_flyover_to_dir(const FlyoverPlan& plan, const Terrain& terrain, const FlyoverRunOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const FrameRange range = resolve_frame_range(options.range, int(plan.frames.size()));
  const fs::path dir(options.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec))
    throw Error("--out", options.out_dir + " is not a folder and cannot be created" +
                             (ec ? ": " + ec.message() : std::string()));

  std::map<int, Record> records = read_records(dir);
  std::ofstream log(dir / kProgressLog, std::ios::app);
  if (!log) throw Error("--out", (dir / kProgressLog).string() + " cannot be written");

  FlyoverRunResult result;
  // The contact sheet's frames are kept in memory as they pass (no PNGs to read back without them).
  const std::vector<int> shown = contact_sheet_frames(range, plan.contact_sheet.count);
  const std::set<int> wanted(shown.begin(), shown.end());
  std::map<int, Image> thumbs;
  const int total = range.last - range.first + 1;
  // A frame's PNG is encoded and written on a second thread while the next frame renders
  // (encoding costs about as much as rendering at 1280x720). Its record is logged once written.
  struct Pending {
    std::future<void> done;
    int index = -1;
    FrameRecord frame;
  } pending;
  std::map<int, FrameRecord> without_png;  // rendered in this run with no PNG (video only): frames.json's
  auto finish_pending = [&] {
    if (!pending.done.valid()) return;
    pending.done.get();         // rethrows a write error
    if (!options.write_pngs) {  // no PNG on disk: nothing to record for a resume
      without_png[pending.index] = pending.frame;
      without_png[pending.index].has_png = false;
      return;
    }
    const FlyoverFrame& f = plan.frames[std::size_t(pending.index)];
    records[pending.index] = {f.hash, pending.frame};
    log << json{{"index", pending.index},
                {"hash", f.hash},
                {"render_ms", pending.frame.render_ms},
                {"warnings", warnings_or_null(pending.frame)}}
               .dump()
        << '\n'
        << std::flush;
  };
  try {
    for (int k = range.first; k <= range.last; ++k) {
      const FlyoverFrame& f = plan.frames[std::size_t(k)];
      const fs::path file = dir / flyover_frame_name(k);
      auto rec = records.find(k);
      const bool keep =
          options.write_pngs && rec != records.end() && rec->second.hash == f.hash && frame_on_disk(file, f.camera);
      if (keep) {
        ++result.kept;
        finish_pending();  // frames reach on_image in order
        if (options.on_image || wanted.count(k)) {
          Image image = read_png_rgb(file.string());
          if (options.on_image) options.on_image(k, image);
          if (wanted.count(k)) thumbs[k] = std::move(image);
        }
      } else {
        RenderOutput out = render_flyover_frame(plan, terrain, k, options.threads);
        finish_pending();
        pending.index = k;
        pending.frame = frame_record(out);
        if (wanted.count(k)) thumbs[k] = out.image;
        pending.done =
            std::async(std::launch::async, [image = std::move(out.image), path = file.string(), &plan, &options, k] {
              if (options.write_pngs) codec::write_png(path, image, flyover_frame_png(plan, k));
              if (options.on_image) options.on_image(k, image);
            });
        ++result.rendered;
        result.render_ms_total += out.stats.ms;
      }
      if (options.on_frame) options.on_frame(k - range.first + 1, total, keep);
    }
    finish_pending();
  } catch (...) {
    try {
      finish_pending();  // an interruption keeps the frame already rendered
    } catch (...) {
    }
    throw;
  }

  // frames.json: every frame of the plan with its pose; a frame's file and record when its PNG is
  // present with a matching record (inside the range or not), else "file" null (docs/flyover.md).
  std::vector<int> all;
  std::vector<FrameRecord> frame_records;
  for (int k = 0; k < int(plan.frames.size()); ++k) {
    all.push_back(k);
    FrameRecord frame;
    frame.has_png = false;
    if (auto shown = without_png.find(k); shown != without_png.end()) frame = shown->second;
    auto rec = records.find(k);
    if (rec != records.end() && rec->second.hash == plan.frames[std::size_t(k)].hash) {
      const bool in_range = k >= range.first && k <= range.last;
      if (in_range || frame_on_disk(dir / flyover_frame_name(k), plan.frames[std::size_t(k)].camera))
        frame = rec->second.frame;
    }
    frame_records.push_back(frame);
  }
  result.frames_json_path = (dir / "frames.json").string();
  write_text_atomically(result.frames_json_path, flyover_frames_json(plan, all, frame_records).dump(1) + "\n");
  log.close();
  fs::remove(dir / kProgressLog, ec);  // its records are in frames.json now

  if (!shown.empty() && !options.contact_sheet_name.empty()) {
    std::vector<Image> images;
    for (int k : shown) images.push_back(std::move(thumbs.at(k)));
    result.contact_sheet_path = (dir / options.contact_sheet_name).string();
    codec::write_png(result.contact_sheet_path, make_contact_sheet(images, plan.contact_sheet), plan.png);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace voxel
