// The partitioned ingest: ingest_plan, ingest_part, ingest_finish (voxel/ingest/ingest.hpp,
// docs/scale.md). Each runs the stages of ingest_stages.hpp that ingest() runs, on its share:
//   plan:   the DEM's grid, the imagery's bands and statistics, and one streaming pass over the
//           DEM for what is global: the height range (quantisation, the fill's clamp), the voids
//           and which of them valid data encloses (void_components.hpp). When the tiles' encoding
//           or the nodata code depends on how many voids the fill reaches, the plan fills a work
//           copy to count them (a second read of the DEM).
//   part K: level-0 rows [a, b) (whole blocks of tile x 2^split rows), read from the DEM with the
//           fill's and the shading's halo; their tiles on levels 0..split; the rows level `split`
//           passes down go to tail-K.bin.
//   finish: the tails in order through levels split+1.., the manifest from the plan and the
//           parts' counts, the VRTs, one rename into place.
// The texel store (.tilestore/, texel_store_writer.hpp) is made empty by the plan, so that no two
// parts race to create its files; every part packs its tiles into their fixed slots and the finish
// its levels, then stamps it with the committed manifest's key, as a one-process ingest does.
// Every file a step writes is whole before it is renamed to its name, so a step killed at any
// moment is re-run from the start without harm.
#include "partition.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string_view>

#include "dataset_output.hpp"
#include "grid_resolution.hpp"
#include "ingest_stages.hpp"
#include "void_fill.hpp"
#include "voxel/core/error.hpp"
#include "voxel/render/texel_store_writer.hpp"

namespace voxel {

using namespace ingest_detail;
namespace fs = std::filesystem;

namespace ingest_detail {

nlohmann::json options_signature(const IngestOptions& o) {
  auto opt = [](const auto& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"DEM", o.dem},
          {"--imagery", o.imagery},
          {"--bits", o.bits},
          {"--tile", o.tile},
          {"--periodic", o.periodic},
          {"--hillshade", algorithm_name(o.hillshade)},
          {"--azimuth", o.azimuth},
          {"--altitude", o.altitude},
          {"--z-factor", o.z_factor},
          {"--color", int(o.color)},
          {"--shadows", o.shadows},
          {"--exaggeration", o.exaggeration},
          {"--target-crs", o.target_crs},
          {"--resolution", o.resolution ? nlohmann::json(*o.resolution)
                                        : nlohmann::json(o.grid_from == GridFrom::dem ? "dem" : "imagery")},
          {"--cell-size", opt(o.cell_size)},
          {"--lod-height", o.lod_height == LodHeight::max ? "max" : "mean"},
          {"--fill-distance", o.fill_distance},
          {"--nodata-as", o.nodata_as == NodataAs::sea ? "sea" : "void"},
          {"--relief-colors", o.relief_colors},
          {"--ao", o.ao},
          {"--ao-directions", o.ao_directions},
          {"--ao-radius", o.ao_radius},
          {"--bands", o.bands},
          {"--stretch", o.stretch},
          {"--resampling", resampling_name(o.resampling)},
          {"--z-unit", o.z_unit}};
}

void check_same_options(const nlohmann::json& planned, const nlohmann::json& given) {
  for (const auto& [key, value] : given.items()) {
    const bool missing = !planned.contains(key);
    if (!missing && planned[key] == value) continue;
    throw Error(key, "differs from the plan's (" + (missing ? std::string("absent") : planned[key].dump()) +
                         " in the plan, " + value.dump() +
                         " here); give every step of a partitioned ingest the plan's options");
  }
}

std::string staging_dir(const std::string& out) {
  fs::path target = fs::absolute(fs::path(out));
  if (target.filename().empty()) target = target.parent_path();
  return (target.parent_path() / ("." + target.filename().string() + ".parts")).string();
}

}  // namespace ingest_detail

namespace {

// --- files -----------------------------------------------------------------------------------

std::string plan_dir(const std::string& out) { return staging_dir(out) + "/.plan"; }

// Writes `pieces` one after another to `path` through a temporary name and a rename: the file is
// whole or absent. Nothing joins the pieces in memory: a part's tail is a strip's heights and
// colours, and a joined copy of them raised the part's peak (docs/scale.md).
void write_whole(const std::string& path, std::initializer_list<std::string_view> pieces) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    for (std::string_view bytes : pieces) f.write(bytes.data(), std::streamsize(bytes.size()));
    f.flush();
    if (!f) throw Error(path, "cannot be written (disk full?)");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(path, "cannot be renamed into place: " + ec.message());
}

std::string read_whole(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path, "cannot be read");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

nlohmann::json read_json(const std::string& path) {
  try {
    return nlohmann::json::parse(read_whole(path));
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, std::string("is not valid JSON: ") + e.what());
  }
}

// --- the plan --------------------------------------------------------------------------------

nlohmann::json band_plan_json(const BandPlan& p) {
  return {{"colour", p.colour},
          {"palette", p.palette},
          {"alpha", p.alpha},
          {"stretch", {{"kind", int(p.stretch.kind)}, {"low", p.stretch.low}, {"high", p.stretch.high}}},
          {"range", p.range},
          {"interpretation", p.interpretation},
          {"warning", p.warning}};
}

BandPlan band_plan_of(const nlohmann::json& j) {
  BandPlan p;
  p.colour = j.at("colour").get<std::array<int, 3>>();
  p.palette = j.at("palette").get<bool>();
  p.alpha = j.at("alpha").get<int>();
  p.stretch.kind = Stretch::Kind(j.at("stretch").at("kind").get<int>());
  p.stretch.low = j.at("stretch").at("low").get<double>();
  p.stretch.high = j.at("stretch").at("high").get<double>();
  p.range = j.at("range").get<std::array<std::array<double, 2>, 3>>();
  p.interpretation = j.at("interpretation").get<std::vector<std::string>>();
  p.warning = j.at("warning").get<std::string>();
  return p;
}

// The split level: the highest whose blocks (tile x 2^level rows) still give every part one.
int split_level(int height, int tile, int levels, int parts) {
  int j = 0;
  while (j + 1 < levels &&
         (std::int64_t(height) + (std::int64_t(tile) << (j + 1)) - 1) / (std::int64_t(tile) << (j + 1)) >= parts)
    ++j;
  return j;
}

struct Plan {
  nlohmann::json j;
  int parts = 0, width = 0, height = 0, split = 0, block = 0;
  WorkPlan work;
  std::int64_t voids = 0, enclosed = 0;
  bool has_nodata = false, mostly_nodata = false;
  std::vector<BandPlan> imagery;
  std::vector<std::string> warnings;
  // Level-0 rows [a, b) of part k.
  std::array<int, 2> rows(int k) const {
    const int blocks = (height + block - 1) / block;
    const int b0 = int(std::int64_t(blocks) * k / parts), b1 = int(std::int64_t(blocks) * (k + 1) / parts);
    return {std::min(height, b0 * block), std::min(height, b1 * block)};
  }
};

void check_parts(int parts) {
  if (parts < 1 || parts > 1000000) throw Error("--parts", std::to_string(parts) + " is outside [1, 1000000]");
}

// Reads DIR's plan and checks that this step has its options and its --parts.
Plan read_plan(const IngestOptions& o, int parts) {
  const std::string path = plan_dir(o.out) + "/plan.json";
  if (!fs::exists(path))
    throw Error(o.out, "has no plan (" + path + " is absent); run `voxel ingest ... --parts N --plan` first");
  Plan p;
  p.j = read_json(path);
  try {
    check_same_options(p.j.at("options"), options_signature(o));
    p.parts = p.j.at("parts").get<int>();
    if (p.parts != parts)
      throw Error("--parts", "differs from the plan's (" + std::to_string(p.parts) + " in the plan, " +
                                 std::to_string(parts) +
                                 " here); give every step of a partitioned ingest the plan's "
                                 "options");
    p.width = p.j.at("width").get<int>();
    p.height = p.j.at("height").get<int>();
    p.split = p.j.at("split_level").get<int>();
    p.block = p.j.at("block_rows").get<int>();
    p.work.min_m = p.j.at("min_m").get<double>();
    p.work.max_m = p.j.at("max_m").get<double>();
    if (p.j.at("enclosed_runs").get<bool>()) p.work.runs_dir = plan_dir(o.out);
    p.voids = p.j.at("voids").get<std::int64_t>();
    p.enclosed = p.j.at("enclosed_voids").get<std::int64_t>();
    p.has_nodata = p.j.at("has_nodata").get<bool>();
    p.mostly_nodata = p.j.at("mostly_nodata").get<bool>();
    for (const auto& b : p.j.at("imagery_plans")) p.imagery.push_back(band_plan_of(b));
    p.warnings = p.j.at("warnings").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, std::string("is not a plan this voxel wrote: ") + e.what());
  }
  return p;
}

// Open the DEM as the plan did and check that its grid is the plan's.
DemSource open_planned_dem(const IngestOptions& o, const Plan& p) {
  DemSource src = open_dem(o);
  if (src.grid.width != p.width || src.grid.height != p.height)
    throw Error(o.dem, "now makes a " + std::to_string(src.grid.width) + " x " + std::to_string(src.grid.height) +
                           " grid, the plan's was " + std::to_string(p.width) + " x " + std::to_string(p.height) +
                           "; run --plan again");
  return src;
}

ColorPlan planned_color(const IngestOptions& o, const Grid& grid, const Plan& p) {
  ColorPlan color = plan_color(o, grid, false);
  color.imagery.plans = p.imagery;
  color.warnings = p.warnings;
  if (color.use_ramp) color.ramp = color.ramp.resolved(p.work.min_m, p.work.max_m);
  return color;
}

Quantizer planned_quantizer(const IngestOptions& o, const Plan& p) {
  return Quantizer::from_range(o.bits, p.work.min_m, p.work.max_m, p.has_nodata);
}

// The manifest's height codes as the finish commits them (scale, offset, nodata code, min_m: what
// the texel store's map is made from), known from the plan: only whether any sample is left
// nodata decides the codes, not how many.
Manifest planned_elevation(const IngestOptions& o, const Grid& grid, const Plan& p) {
  Manifest m = grid_manifest(o, grid);
  Elevation e;
  e.q = planned_quantizer(o, p);
  e.range = {p.work.min_m, p.work.max_m};
  e.nodata_samples = p.has_nodata ? 1 : 0;
  set_elevation(m, o, e);
  return m;
}

// The parts and the finish write into the store only when the plan made it (VOXEL_TILE_STORE=off
// at the plan: no store, as a one-process ingest makes none).
void write_planned_texel_store(DatasetWriter& writer, const IngestOptions& o, const Grid& grid, const Plan& p) {
  if (fs::is_directory(staging_dir(o.out) + "/.tilestore")) writer.write_texel_store(planned_elevation(o, grid, p));
}

void refuse_periodic(const IngestOptions& o) {
  if (o.periodic)
    throw Error("--periodic",
                "a periodic map cannot be ingested in parts (its wrap corrections and their height range need the "
                "whole map); ingest it in one process (without --parts)");
}

// --- the tails -------------------------------------------------------------------------------

std::string tail_path(const std::string& out, int k) { return plan_dir(out) + "/tail-" + std::to_string(k) + ".bin"; }
std::string done_path(const std::string& out, int k) { return plan_dir(out) + "/part-" + std::to_string(k) + ".json"; }

void write_tail(const std::string& path, const Raster<float>& z, const RgbRaster& rgb) {
  const std::int32_t dims[2] = {z.width, z.height};
  write_whole(path, {{reinterpret_cast<const char*>(dims), sizeof dims},
                     {reinterpret_cast<const char*>(z.v.data()), z.v.size() * sizeof(float)},
                     {reinterpret_cast<const char*>(rgb.rgb.data()), rgb.rgb.size()}});
}

void read_tail(const std::string& path, Raster<float>& z, RgbRaster& rgb) {
  const std::string bytes = read_whole(path);
  std::int32_t dims[2] = {0, 0};
  if (bytes.size() >= 8) std::memcpy(dims, bytes.data(), 8);
  const std::size_t n = std::size_t(std::max(0, dims[0])) * std::size_t(std::max(0, dims[1]));
  if (bytes.size() != 8 + n * 7) throw Error(path, "is truncated; run its part again");
  z = Raster<float>(dims[0], dims[1]);
  rgb = RgbRaster(dims[0], dims[1]);
  if (n == 0) return;  // an empty part's tail: no rows (memcpy's pointers may not be null)
  std::memcpy(z.v.data(), bytes.data() + 8, n * sizeof(float));
  std::memcpy(rgb.rgb.data(), bytes.data() + 8 + n * sizeof(float), n * 3);
}

ProgressFn reporter(const ProgressFn& progress) {
  return [progress](double f, const std::string& stage) {
    if (progress) progress(f, stage);
  };
}

}  // namespace

int ingest_plan(const IngestOptions& o, int parts, const ProgressFn& progress) {
  const ProgressFn report = reporter(progress);
  validate(o);
  check_parts(parts);
  refuse_periodic(o);
  check_target(o);
  prepare_gdal();
  report(0.0, "open");
  const DemSource src = open_dem(o);
  check_disk_space(o, src.grid, false);
  const Manifest m = grid_manifest(o, src.grid);
  ColorPlan color = plan_color(o, src.grid);
  if (const std::string n = src.resolution.notice(); !n.empty()) color.warnings.push_back(n);

  // A fresh staging folder: the parts of an older plan are not this one's.
  const std::string staging = staging_dir(o.out), dir = plan_dir(o.out);
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw Error(o.out, "cannot create the staging folder " + staging);

  // The global pass: range, voids, enclosed voids (their runs stay in the plan folder).
  report(0.05, "read");
  WorkSpec spec;
  spec.strip_rows = o.tile;
  spec.fill_distance = fill_distance_on_grid(o.fill_distance, src.resolution);
  spec.runs_dir = dir;
  spec.store = false;
  const WorkDem stats(src, dir, o.dem, spec);
  const std::int64_t samples = std::int64_t(src.grid.width) * src.grid.height;
  const std::int64_t voids = stats.voids(), enclosed = stats.enclosed();
  // nodata = voids - filled, filled <= enclosed: counted by filling only when it decides something.
  std::int64_t nodata = voids - enclosed;
  const bool undecided =
      enclosed > 0 && (nodata == 0 || mostly_nodata(nodata, src.grid) != mostly_nodata(voids, src.grid));
  if (undecided) {
    report(0.5, "fill count");
    const std::string work_dir = dir + "/work-plan";
    fs::create_directories(work_dir, ec);
    WorkSpec full = spec;
    full.store = true;
    full.runs_dir = work_dir;
    nodata = WorkDem(src, work_dir, o.dem, full).nodata();
    fs::remove_all(work_dir, ec);
  }
  nlohmann::json imagery = nlohmann::json::array();
  for (const auto& b : color.imagery.plans) imagery.push_back(band_plan_json(b));
  const int split = split_level(m.height, o.tile, m.levels, parts);
  const nlohmann::json plan = {{"format", "voxel-ingest-plan"},
                               {"version", 1},
                               {"options", options_signature(o)},
                               {"parts", parts},
                               {"width", src.grid.width},
                               {"height", src.grid.height},
                               {"levels", m.levels},
                               {"split_level", split},
                               {"block_rows", o.tile << split},
                               {"min_m", stats.min_m()},
                               {"max_m", stats.max_m()},
                               {"voids", voids},
                               {"enclosed_voids", enclosed},
                               {"enclosed_runs", enclosed > 0},
                               {"has_nodata", nodata > 0},
                               {"mostly_nodata", mostly_nodata(nodata, src.grid)},
                               {"imagery_plans", imagery},
                               {"warnings", color.warnings},
                               {"samples", samples}};
  write_whole(dir + "/plan.json", {plan.dump(2) + "\n"});
  // The texel store's files, empty (sparse) and keyed "unfinished" until the finish stamps them.
  const TexelStoreWriter store(staging, planned_elevation(o, src.grid, read_plan(o, parts)).info(""));
  report(1.0, "planned");
  return parts;
}

void ingest_part(const IngestOptions& o, int parts, int part, const ProgressFn& progress) {
  const ProgressFn report = reporter(progress);
  validate(o);
  check_parts(parts);
  if (part < 0 || part >= parts)
    throw Error("--part", std::to_string(part) + " is outside [0, " + std::to_string(parts - 1) + "]");
  const Plan p = read_plan(o, parts);
  prepare_gdal();
  const DemSource src = open_planned_dem(o, p);
  const Manifest m = grid_manifest(o, src.grid);
  const ColorPlan color = planned_color(o, src.grid, p);
  const auto [a, b] = p.rows(part);
  nlohmann::json done = {{"part", part}, {"parts", parts}, {"rows", {a, b}},    {"voids", 0},
                         {"filled", 0},  {"tiles", 0},     {"max_error_m", 0.0}};
  ::unlink(done_path(o.out, part).c_str());
  if (a < b) {
    const HeightRange range{p.work.min_m, p.work.max_m};
    const StripShading shading = strip_shading(o, src.grid, range);
    const int ts = o.tile, H = src.grid.height;
    WorkSpec spec;
    spec.strip_rows = ts;
    spec.fill_distance = fill_distance_on_grid(o.fill_distance, src.resolution);
    spec.y_begin = std::max(0, (a - shading.halo) / ts * ts);
    spec.y_end = std::min(H, (b + shading.halo + ts - 1) / ts * ts);
    spec.plan = &p.work;
    const std::string work_dir = plan_dir(o.out) + "/work-" + std::to_string(part);
    std::error_code ec;
    fs::remove_all(work_dir, ec);
    fs::create_directories(work_dir, ec);
    report(0.05, "read");
    auto work = std::make_unique<WorkDem>(src, work_dir, o.dem, spec);
    DatasetWriter writer(o.out, m, true, staging_dir(o.out));
    write_planned_texel_store(writer, o, src.grid, p);
    PyramidWriter pyramid(writer, m, planned_quantizer(o, p), o.lod_height, {a, p.split, 0});
    write_strips(o, src.grid, *work, WrapFix{}, color, shading, range, pyramid, report, a, b);
    done["voids"] = work->voids_in(a, b);
    done["filled"] = work->filled_in(a, b);
    done["tiles"] = pyramid.tiles();
    done["max_error_m"] = pyramid.max_error_level0();
    work.reset();
    fs::remove_all(work_dir, ec);
    write_tail(tail_path(o.out, part), pyramid.tail_z(), pyramid.tail_rgb());
  } else {
    write_tail(tail_path(o.out, part), Raster<float>(), RgbRaster());
  }
  write_whole(done_path(o.out, part), {done.dump() + "\n"});
  report(1.0, "done");
}

IngestResult ingest_finish(const IngestOptions& o, int parts, const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const ProgressFn report = reporter(progress);
  validate(o);
  check_parts(parts);
  check_target(o);
  const Plan p = read_plan(o, parts);
  // Every part, done for this plan, before anything is built.
  std::vector<nlohmann::json> done;
  std::string missing;
  for (int k = 0; k < parts; ++k) {
    if (!fs::exists(done_path(o.out, k))) {
      missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      continue;
    }
    done.push_back(read_json(done_path(o.out, k)));
  }
  if (!missing.empty())
    throw Error("--finish", "parts " + missing + " of " + std::to_string(parts) +
                                " have not finished (no part-K.json in " + plan_dir(o.out) +
                                "); run `voxel ingest ... --parts N --part K` for each");
  prepare_gdal();
  const DemSource src = open_planned_dem(o, p);
  Manifest m = grid_manifest(o, src.grid);
  const ColorPlan color = planned_color(o, src.grid, p);
  Elevation e;
  e.range = {p.work.min_m, p.work.max_m};
  e.q = planned_quantizer(o, p);
  e.voids = p.voids;
  e.enclosed_voids = p.enclosed;
  int tiles = 0;
  double max_error = 0;
  std::int64_t voids = 0;
  for (const auto& d : done) {
    voids += d.at("voids").get<std::int64_t>();
    e.voids_filled += d.at("filled").get<std::int64_t>();
    tiles += d.at("tiles").get<int>();
    max_error = std::max(max_error, d.at("max_error_m").get<double>());
  }
  e.nodata_samples = e.voids - e.voids_filled;
  if (voids != p.voids || (e.nodata_samples > 0) != p.has_nodata)
    throw Error(plan_dir(o.out), "the parts' counts (" + std::to_string(voids) + " voids, " +
                                     std::to_string(e.nodata_samples) +
                                     " left nodata) disagree with the plan's; run --plan and every part again");

  // The levels above the split, from the parts' tails in order.
  DatasetWriter writer(o.out, m, o.force, staging_dir(o.out));
  write_planned_texel_store(writer, o, src.grid, p);
  PyramidWriter pyramid(writer, m, e.q, o.lod_height, {0, 1 << 30, p.split + 1});
  for (int k = 0; k < parts; ++k) {
    Raster<float> z;
    RgbRaster rgb;
    read_tail(tail_path(o.out, k), z, rgb);
    if (z.height > 0) pyramid.push_level(p.split, std::move(z), std::move(rgb));
    report(0.9 * (k + 1) / parts, "pyramid");
  }
  tiles += pyramid.tiles();
  describe(m, o, src, color, e, WrapFix{}, max_error);
  // The plan leaves the staging folder before it becomes the dataset (back if the commit fails).
  const std::string aside = staging_dir(o.out) + "-plan";
  std::error_code ec;
  fs::remove_all(aside, ec);
  fs::rename(plan_dir(o.out), aside, ec);
  if (ec) throw Error(plan_dir(o.out), "cannot be moved aside: " + ec.message());
  try {
    write_vrts_and_commit(writer, m, src.grid);
  } catch (...) {
    fs::rename(aside, plan_dir(o.out), ec);
    throw;
  }
  fs::remove_all(aside, ec);
  report(1.0, "done");
  return result_of(o, m, e, color, tiles, max_error, t0);
}

}  // namespace voxel
