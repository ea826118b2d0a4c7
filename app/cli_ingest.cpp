// `voxel ingest DEM [--imagery IMG ...] --out DIR ...`: parses flags into IngestOptions and calls
// voxel::ingest(). Progress (--progress: a bar on a terminal by default, or JSON lines); --json prints the summary.
#include <malloc.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "ingest_cli.hpp"
#include "progress.hpp"
#include "voxel/core/error.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel {

namespace {

struct IngestFlags {
  IngestOptions o;
  std::string hillshade = "horn", color = "auto", lod = "max", nodata_as = "void", resampling = "bilinear";
  std::string resolution;  // dem, imagery or METRES
  double cell_size = 0;
  bool json = false;
  std::string progress = "auto";
  int parts = 0, part = -1;  // partitioned ingest (docs/scale.md)
  bool plan = false, finish = false;
};

enum class Step { whole, plan, part, finish };

// --parts N with exactly one of --plan, --part K, --finish; none of them without --parts.
Step partition_step(const IngestFlags& f, const CLI::App& cmd) {
  const bool parts = cmd.count("--parts") > 0, part = cmd.count("--part") > 0;
  const int steps = int(f.plan) + int(part) + int(f.finish);
  if (!parts) {
    if (steps > 0)
      throw Error("--parts", "--plan, --part and --finish are steps of a partitioned ingest: give --parts N");
    return Step::whole;
  }
  if (steps != 1) throw Error("--parts", "give exactly one of --plan, --part K or --finish with --parts N");
  return f.plan ? Step::plan : part ? Step::part : Step::finish;
}

// --resolution METRES: the whole text a number; the domain (> 0, finite, within the sample limit) is
// the library's to check, so that both callers refuse the same values.
double parse_resolution_metres(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    throw Error("--resolution", "'" + text + "' is not dem, imagery or a cell size in the DEM CRS's unit");
  return v;
}

void run(IngestFlags& f, const CLI::App& cmd) {
  IngestOptions o = f.o;
  if (f.hillshade == "horn")
    o.hillshade = HillshadeAlgorithm::horn;
  else if (f.hillshade == "zevenbergen-thorne")
    o.hillshade = HillshadeAlgorithm::zevenbergen_thorne;
  else if (f.hillshade == "none")
    o.hillshade = HillshadeAlgorithm::none;
  else
    o.hillshade = HillshadeAlgorithm::multidirectional;
  if (f.color == "imagery")
    o.color = ColorMode::imagery;
  else if (f.color == "tint")
    o.color = ColorMode::tint;
  else if (f.color == "shade")
    o.color = ColorMode::shade;
  else if (f.color == "relief")
    o.color = ColorMode::relief;
  else
    o.color = ColorMode::automatic;
  o.lod_height = f.lod == "max" ? LodHeight::max : LodHeight::mean;
  o.nodata_as = f.nodata_as == "sea" ? NodataAs::sea : NodataAs::void_;
  o.resampling = f.resampling == "nearest"   ? Resampling::nearest
                 : f.resampling == "cubic"   ? Resampling::cubic
                 : f.resampling == "lanczos" ? Resampling::lanczos
                                             : Resampling::bilinear;
  if (cmd.count("--resolution")) {
    if (f.resolution == "dem")
      o.grid_from = GridFrom::dem;
    else if (f.resolution == "imagery")
      o.grid_from = GridFrom::imagery;
    else
      o.resolution = parse_resolution_metres(f.resolution);
  }
  if (cmd.count("--cell-size")) o.cell_size = f.cell_size;
  // The strips allocate and free buffers of a few MiB each; glibc would mmap and unmap every one
  // (a page fault per 4 KiB on each reuse). Keeping them in the heap saves ~10 % of the CPU time
  // on wide DEMs (docs/ingest.md) at the cost of a few MiB of peak memory.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  ProgressFn progress;
  auto reporter = std::make_shared<cli::Progress>(f.json && f.progress == "auto" ? cli::ProgressMode::none
                                                                                 : cli::progress_mode(f.progress));
  if (reporter->active()) progress = [reporter](double fr, const std::string& stage) { reporter->stage(fr, stage); };
  // A usage problem found before any work (README's exit codes): an existing --out is bad input.
  std::error_code exists_ec;
  if (!o.force && std::filesystem::exists(o.out, exists_ec)) {
    if (f.json) std::cout << nlohmann::json{{"error", o.out + " already exists"}, {"subject", "--out"}}.dump() << "\n";
    std::cerr << "voxel ingest: error: --out: " << o.out << " already exists; pass --force to replace it\n";
    std::exit(cli::kExitBadInput);
  }
  try {
    const Step step = partition_step(f, cmd);
    if (step == Step::plan) {
      const int n = ingest_plan(o, f.parts, progress);
      reporter->finish();
      std::cout << n << "\n";
      return;
    }
    if (step == Step::part) {
      ingest_part(o, f.parts, f.part, progress);
      reporter->finish();
      if (!cli::quiet()) std::cerr << "voxel ingest: part " << f.part << " of " << f.parts << " done\n";
      return;
    }
    IngestResult r = step == Step::finish ? ingest_finish(o, f.parts, progress) : ingest(o, progress);
    reporter->finish();
    for (const auto& w : r.warnings) std::cerr << "voxel ingest: warning: " << w << "\n";
    if (f.json)
      std::cout << r.summary().dump(2) << "\n";
    else if (!cli::quiet())
      std::cerr << "voxel ingest: wrote " << r.out << " (" << r.width << " x " << r.height << ", " << r.levels
                << " levels, " << r.tiles << " tiles, " << r.voids_filled << " voids filled, " << r.nodata_samples
                << " nodata) in " << r.seconds << " s\n";
  } catch (const Error& e) {
    reporter->finish();
    if (f.json) std::cout << nlohmann::json{{"error", e.what()}, {"subject", e.subject()}}.dump() << "\n";
    std::cerr << "voxel ingest: error: " << e.what() << "\n";
    // Exit codes (README): an error about an input file or a flag is bad input (2), others 1.
    bool input = e.subject() == o.dem || e.subject().rfind("--", 0) == 0;
    for (const auto& i : o.imagery) input = input || e.subject() == i;
    std::exit(input ? cli::kExitBadInput : cli::kExitFailure);
  }
}

}  // namespace

void add_ingest_command(CLI::App& app) {
  auto flags = std::make_shared<IngestFlags>();
  auto& o = flags->o;
  auto* cmd = app.add_subcommand("ingest", "GeoTIFF (any GDAL raster) DEM + imagery -> tiled, hillshaded dataset");
  cmd->add_option("DEM", o.dem,
                  "DEM raster: a file GDAL reads (GeoTIFF, VRT...), a GDAL path (/vsicurl/, /vsis3/, /vsizip/...) "
                  "or an http(s):// URL")
      ->required();
  cmd->add_option("--imagery", o.imagery,
                  "imagery raster(s) warped onto the DEM grid (RGB, grey or palette; file, GDAL path or URL)");
  cmd->add_option("--z-unit", o.z_unit,
                  "the DEM's height unit, overriding what it declares: m, ft, ftUS or FACTOR (metres per unit)");
  cmd->add_option("--config", o.gdal_config,
                  "GDAL configuration option KEY VALUE, repeatable (AWS_S3_ENDPOINT, GDAL_HTTP_MAX_RETRY, ...)");
  cmd->add_flag("--allow-vrt-sources", o.allow_vrt_sources,
                "VRT inputs may read any file (sources outside their folder, raw raster bands): trusted inputs only");
  cmd->add_option("--out", o.out, "dataset folder to write")->required();
  cmd->add_option("--bits", o.bits, "height code bits")->check(CLI::IsMember({8, 16}))->capture_default_str();
  cmd->add_option("--tile", o.tile, "tile side in samples")->check(CLI::Range(16, 4096))->capture_default_str();
  cmd->add_flag("--periodic", o.periodic, "blend a border band so the map tiles seamlessly");
  cmd->add_option("--hillshade", flags->hillshade, "shading algorithm")
      ->check(CLI::IsMember({"horn", "zevenbergen-thorne", "multidirectional", "none"}))
      ->capture_default_str();
  cmd->add_option("--azimuth", o.azimuth, "sun azimuth, degrees clockwise from north")->capture_default_str();
  cmd->add_option("--altitude", o.altitude, "sun altitude, degrees in (0, 90]")->capture_default_str();
  cmd->add_option("--z-factor", o.z_factor, "vertical factor for shading (as gdaldem -z)")->capture_default_str();
  cmd->add_option("--color", flags->color,
                  "colour: imagery x shade, tint x shade, relief ramp x shade, or the shade alone (grey)")
      ->check(CLI::IsMember({"auto", "imagery", "tint", "shade", "relief"}))
      ->capture_default_str();
  cmd->add_flag("--shadows", o.shadows, "cast shadows (march towards the sun)");
  cmd->add_option("--exaggeration", o.exaggeration, "vertical exaggeration for shading/shadows (recorded)")
      ->capture_default_str();
  cmd->add_option("--target-crs", o.target_crs, "warp the DEM to this projected CRS (e.g. EPSG:32633)");
  cmd->add_option("--resolution", flags->resolution,
                  "dataset grid: the DEM's (dem), the imagery's up to 4x the DEM's samples per axis (imagery, "
                  "the default; the DEM's without imagery), or METRES per sample in the DEM CRS's horizontal unit "
                  "(metres for UTM); heights cubic on a grid finer than the DEM");
  cmd->add_option("--cell-size", flags->cell_size, "cell size in metres for a DEM without georeferencing");
  cmd->add_option("--lod-height", flags->lod, "pyramid height downsampling")
      ->check(CLI::IsMember({"mean", "max"}))
      ->capture_default_str();
  cmd->add_option("--fill-distance", o.fill_distance,
                  "fill voids that valid data encloses, at most N samples from it (0: none); the rest stay nodata")
      ->capture_default_str();
  cmd->add_option("--nodata-as", flags->nodata_as, "what nodata is: void (no terrain) or sea (water at the sea level)")
      ->check(CLI::IsMember({"void", "sea"}))
      ->capture_default_str();
  cmd->add_option("--relief-colors", o.relief_colors,
                  "gdaldem color-relief colour file, or a named ramp: hypsometric, grey, bathymetric");
  cmd->add_flag("--ao", o.ao, "bake ambient occlusion (sky-view factor) into the colour");
  cmd->add_option("--ao-directions", o.ao_directions, "ambient occlusion: horizon directions")->capture_default_str();
  cmd->add_option("--ao-radius", o.ao_radius, "ambient occlusion: horizon search radius in samples")
      ->capture_default_str();
  cmd->add_option("--bands", o.bands, "imagery bands as R,G,B (1-based), e.g. 3,2,1 for Landsat natural colour")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--stretch", o.stretch,
                  "imagery contrast stretch per band: none, minmax or pLOW-HIGH percent clip (default p2-98, none "
                  "for 8-bit RGB)");
  cmd->add_option("--resampling", flags->resampling, "warp resampling of the DEM and the imagery")
      ->check(CLI::IsMember({"nearest", "bilinear", "cubic", "lanczos"}))
      ->capture_default_str();
  cmd->add_flag("--force", o.force, "replace an existing dataset");
  cmd->add_option("--parts", flags->parts,
                  "partitioned ingest in N parts (docs/scale.md): with --plan, --part K or --finish");
  cmd->add_flag("--plan", flags->plan, "partitioned ingest: write the plan beside --out and print N");
  cmd->add_option("--part", flags->part, "partitioned ingest: run part K (0..N-1), in any order, on any machine");
  cmd->add_flag("--finish", flags->finish, "partitioned ingest: check every part, build the pyramid, commit");
  cmd->add_flag("--json", flags->json, "print a JSON summary on stdout");
  cli::add_progress_option(*cmd, flags->progress);
  cmd->callback([flags, cmd] { run(*flags, *cmd); });
}

}  // namespace voxel
