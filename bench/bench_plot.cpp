#include "bench_plot.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <vector>

#include "voxel/core/error.hpp"

namespace voxel::bench {

namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Pareto points sorted by time, as a staircase file.
void write_front(const nlohmann::json& variants, const fs::path& file) {
  std::vector<std::pair<double, double>> front;
  for (const auto& v : variants)
    if (v["pareto"].get<bool>()) front.emplace_back(v["ms"].get<double>(), v["mae"].get<double>());
  std::sort(front.begin(), front.end());
  std::ofstream f(file);
  for (auto [ms, mae] : front) f << ms << " " << mae << "\n";
}

}  // namespace

void write_trade_plot(const nlohmann::json& trade, const fs::path& out) {
  const fs::path dir = out / "plot";
  fs::create_directories(dir);
  fs::remove(out / "trade.png");  // so a failed gnuplot run cannot leave an old plot looking new
  std::ofstream gp(dir / "trade.gp");
  const auto& views = trade["views"];
  const int n = int(views.size());
  if (n == 0) throw Error("trade.png", "no scene was measured, nothing to plot");
  const int cols = n >= 3 ? 3 : n, rows = (n + cols - 1) / cols;
  gp << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
     << "  set terminal pngcairo size " << 520 * cols << "," << 420 * rows << " font 'sans,9' noenhanced\n"
     << "} else {\n  set terminal png size " << 520 * cols << "," << 420 * rows << "\n}\n"
     << "set output " << quoted((out / "trade.png").string()) << "\n"
     << "set multiplot layout " << rows << "," << cols << " title 'voxel bench --suite: time per frame at "
     << trade["sizes"]["error"][0] << "x" << trade["sizes"]["error"][1]
     << " (log) against mean absolute RGB error to reference'\n"
     << "set termoption noenhanced\nset logscale x\nset grid\nset xlabel 'ms per frame (median)'\nset ylabel 'mean "
        "abs. error (0..255)'\n"
     << "set key top right font ',7'\nset yrange [0:*]\nset offsets graph 0.06, graph 0.06, graph 0.1, 0\n";
  for (int k = 0; k < n; ++k) {
    const auto& view = views[k];
    const std::string id = view["id"];
    std::map<std::string, std::ofstream> family_files;
    std::vector<std::string> families;
    std::ofstream presets(dir / (id + "_presets.dat"));
    for (const auto& v : view["variants"]) {
      const std::string family = v["family"];
      const double ms = v["ms"], mae = v["mae"];
      if (family == "preset" || family == "reference") {
        presets << ms << " " << mae << " \"" << v["label"].get<std::string>() << "\"\n";
        continue;
      }
      if (!family_files.count(family)) {
        families.push_back(family);
        family_files.emplace(family, std::ofstream(dir / (id + "_" + family + ".dat")));
      }
      family_files[family] << ms << " " << mae << "\n";
    }
    for (auto& [name, f] : family_files) f.close();
    presets.close();
    const bool curve = view.contains("curve") && !view["curve"].empty();  // the tolerance sweep (issue 28)
    std::vector<std::string> curves;  // one data file per curve, by its spans ("" without)
    if (curve) {
      std::map<std::string, std::ofstream> c;
      for (const auto& p : view["curve"]) {
        const std::string spans = p.value("spans", "");
        if (!c.count(spans)) {
          curves.push_back(spans);
          c.emplace(spans, std::ofstream(dir / (id + "_tolerance" + (spans.empty() ? "" : "_" + spans) + ".dat")));
        }
        c[spans] << p["ms"].get<double>() << " " << p["mae"].get<double>() << "\n";
      }
    }
    write_front(view["variants"], dir / (id + "_front.dat"));
    gp << "set title " << quoted(view["title"].get<std::string>()) << "\n"
       << (k == 0 ? "set key\n" : "unset key\n") << "plot ";
    for (const auto& family : families)
      gp << quoted((dir / (id + "_" + family + ".dat")).string()) << " using 1:2 with linespoints pt 7 ps 0.5 title "
         << quoted(family) << ", ";
    for (const std::string& spans : curves)
      gp << quoted((dir / (id + "_tolerance" + (spans.empty() ? "" : "_" + spans) + ".dat")).string())
         << " using 1:2 with linespoints lw 2 pt 9 ps 0.8 lc rgb " << (spans == "flat" ? "'dark-cyan'" : "'blue'")
         << " title " << quoted("tolerance curve" + (spans.empty() ? "" : ", " + spans + " spans")) << ", ";
    gp << quoted((dir / (id + "_front.dat")).string())
       << " using 1:2 with steps dt 2 lw 2 lc rgb 'black' title 'Pareto front', "
       << quoted((dir / (id + "_presets.dat")).string())
       << " using 1:2 with points pt 5 ps 1.3 lc rgb 'red' title 'presets', '' using 1:2:3 with labels offset 0,1 "
          "font ',9' notitle\n";
  }
  gp << "unset multiplot\n";
  gp.close();
  const std::string cmd =
      "gnuplot " + quoted((dir / "trade.gp").string()) + " 2> " + quoted((dir / "gnuplot.log").string());
  const int rc = std::system(cmd.c_str());
  if (rc != 0 || !fs::exists(out / "trade.png"))
    throw Error("gnuplot", "could not draw " + (out / "trade.png").string() + " (is gnuplot-nox installed? see " +
                               (dir / "gnuplot.log").string() + ")");
}

}  // namespace voxel::bench
