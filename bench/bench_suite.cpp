// voxel bench --suite: runs the parts (scaling, trade, ingest), writes results.json and the plot,
// and with --update-docs the generated block of docs/accuracy.md.
#include "bench_suite.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "bench_common.hpp"
#include "bench_docs.hpp"
#include "bench_ingest.hpp"
#include "bench_plot.hpp"
#include "bench_scaling.hpp"
#include "bench_scenes.hpp"
#include "bench_trade.hpp"
#include "voxel/core/error.hpp"

namespace voxel {

namespace {

std::set<std::string> parse_parts(const std::string& list) {
  static const std::set<std::string> known = {"trade", "ingest", "scaling"};
  std::set<std::string> parts;
  std::stringstream s(list);
  for (std::string p; std::getline(s, p, ',');) {
    if (p.empty()) continue;
    if (!known.count(p)) throw Error("--parts", "'" + p + "' is not one of trade, ingest, scaling");
    parts.insert(p);
  }
  if (parts.empty()) throw Error("--parts", "names no part (trade, ingest, scaling)");
  return parts;
}

void write_json(const std::filesystem::path& file, const nlohmann::json& j) {
  const auto tmp = file.string() + ".tmp";
  {
    std::ofstream o(tmp);
    o << j.dump(1) << "\n";
    if (!o) throw Error(tmp, "write failed");
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace

void run_bench_suite(const SuiteOptions& options_in) {
  SuiteOptions options = options_in;
  if (const char* env = std::getenv("VOXEL_BENCH_PARTS"); env && *env && options.parts == SuiteOptions{}.parts)
    options.parts = env;
  const auto parts = parse_parts(options.parts);
  const bench::Paths paths = bench::locate(options);
  bench::progress("suite: source " + paths.source_root.string() + ", shared data " + paths.shared_data.string() +
                  ", out " + paths.out.string());
  nlohmann::json results = {{"format", "voxel-bench-suite"},
                            {"version", 1},
                            {"machine", bench::machine_json()},
                            {"parts", options.parts},
                            {"skipped", nlohmann::json::array()}};
  // Scaling first: its resident-memory figures are cleanest before the other parts load maps.
  if (parts.count("scaling")) results["scaling"] = bench::run_scaling(paths);
  bench::SceneSet scenes;
  if (parts.count("trade") || parts.count("ingest")) {
    scenes = bench::load_scenes(paths);
    for (const auto& s : scenes.skipped) {
      bench::progress("skipped: " + s);
      results["skipped"].push_back(s);
    }
  }
  if (parts.count("trade")) {
    results["trade"] = bench::run_trade(scenes.views);
    const auto random = bench::random_views(scenes.views, options.seed, options.random_views);
    results["trade"]["random_seed"] = options.seed;
    results["trade"]["random_views"] = bench::run_trade(random, {}, false)["views"];
  }
  if (parts.count("ingest")) results["ingest"] = bench::run_ingest_trade(paths, scenes);
  results["seconds"] = bench::seconds_since_start();
  write_json(paths.out / "results.json", results);
  bench::progress("wrote " + (paths.out / "results.json").string());
  if (results.contains("trade")) {
    bench::write_trade_plot(results["trade"], paths.out);
    bench::progress("wrote " + (paths.out / "trade.png").string());
  }
  if (options.update_docs) {
    bench::update_docs(paths.source_root, paths.out, results);
    bench::progress("updated " + (paths.source_root / "docs" / "accuracy.md").string());
  }
  std::cout << nlohmann::json{{"results", (paths.out / "results.json").string()},
                              {"plot", (paths.out / "trade.png").string()},
                              {"seconds", results["seconds"]}}
                   .dump()
            << "\n";
}

void add_suite_flags(CLI::App& cmd, SuiteOptions& options) {
  cmd.add_option("--data", options.data_dir, "suite: shared data folder (default ../shared/data beside the checkout)");
  cmd.add_option("--parts", options.parts, "suite: comma-separated parts: trade, ingest, scaling");
  cmd.add_option("--seed", options.seed, "suite: seed of the trade's random views");
  cmd.add_option("--random-views", options.random_views, "suite: how many random views the trade adds (0: none)")
      ->check(CLI::Range(0, 200));
}

}  // namespace voxel
