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
#include "ingest_flags.hpp"
#include "progress.hpp"
#include "voxel/core/error.hpp"
#include "voxel/ingest/ingest.hpp"

namespace voxel {

namespace {

struct IngestCliFlags {
  IngestFlags ingest;
  bool json = false;
  std::string progress = "auto";
  int parts = 0, part = -1;  // partitioned ingest (docs/scale.md)
  bool plan = false, finish = false;
};

enum class Step { whole, plan, part, finish };

// --parts N with exactly one of --plan, --part K, --finish; none of them without --parts.
Step partition_step(const IngestCliFlags& f, const CLI::App& cmd) {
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

void run(IngestCliFlags& f, const CLI::App& cmd) {
  IngestOptions o = f.ingest.options(cmd);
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
  auto flags = std::make_shared<IngestCliFlags>();
  auto* cmd = app.add_subcommand("ingest", "GeoTIFF (any GDAL raster) DEM + imagery -> tiled, hillshaded dataset");
  flags->ingest.add_to(*cmd);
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
