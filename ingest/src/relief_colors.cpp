#include "relief_colors.hpp"

#include <strings.h>
#include <unistd.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "voxel/core/error.hpp"

#ifndef VOXEL_RELIEF_SOURCE_DIR
#define VOXEL_RELIEF_SOURCE_DIR ""
#endif

namespace voxel::ingest_detail {

namespace {

struct Named {
  const char* name;
  float r, g, b;
};
// gdaldem's table (from GRASS), channel = int(255 x fraction).
constexpr Named kNamed[] = {{"white", 1, 1, 1},
                            {"black", 0, 0, 0},
                            {"red", 1, 0, 0},
                            {"green", 0, 1, 0},
                            {"blue", 0, 0, 1},
                            {"yellow", 1, 1, 0},
                            {"magenta", 1, 0, 1},
                            {"cyan", 0, 1, 1},
                            {"aqua", 0, 0.75f, 0.75f},
                            {"grey", 0.75f, 0.75f, 0.75f},
                            {"gray", 0.75f, 0.75f, 0.75f},
                            {"orange", 1, 0.5f, 0},
                            {"brown", 0.75f, 0.5f, 0.25f},
                            {"purple", 0.5f, 0, 1},
                            {"violet", 0.5f, 0, 1},
                            {"indigo", 0, 0.5f, 1}};

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ' ' || ch == ',' || ch == '\t' || ch == ':' || ch == '\r') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool parse_double(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && p == end && std::isfinite(v);
}

}  // namespace

ReliefRamp parse_relief_ramp(const std::string& text, const std::string& source) {
  ReliefRamp ramp;
  ramp.source = source;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  for (; std::getline(in, line);) {
    ++line_no;
    const auto f = fields(line);
    if (f.size() < 2 || f[0][0] == '#' || f[0][0] == '/') continue;
    auto fail = [&](const std::string& what) {
      throw Error("--relief-colors", source + " line " + std::to_string(line_no) + ": " + what);
    };
    std::array<int, 3> rgb{};
    if (f.size() >= 4) {
      for (int i = 0; i < 3; ++i) {
        const std::string& s = f[1 + i];
        int v = -1;
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || p != s.data() + s.size() || v < 0 || v > 255)
          fail("colour component '" + s + "' is not an integer in [0, 255]");
        rgb[i] = v;
      }
    } else {
      const Named* n = nullptr;
      for (const auto& c : kNamed)
        if (strcasecmp(c.name, f[1].c_str()) == 0) n = &c;
      if (!n)
        fail("unknown colour '" + f[1] +
             "' (names: white black red green blue yellow magenta cyan aqua grey gray orange brown purple violet "
             "indigo)");
      rgb = {int(255.0 * n->r), int(255.0 * n->g), int(255.0 * n->b)};
    }
    if (strcasecmp(f[0].c_str(), "nv") == 0) {
      ramp.nodata = rgb;
      continue;
    }
    ReliefEntry e;
    e.rgb = rgb;
    if (f[0].size() > 1 && f[0].back() == '%') {
      double pct = 0;
      if (!parse_double(f[0].substr(0, f[0].size() - 1), pct) || pct < 0 || pct > 100)
        fail("percentage '" + f[0] + "' is not in [0%, 100%]");
      e.value = pct / 100;
      e.percent = true;
    } else if (!parse_double(f[0], e.value)) {
      fail("elevation '" + f[0] + "' is not a number of metres, N% or nv");
    }
    ramp.entries.push_back(e);
  }
  if (ramp.entries.empty()) throw Error("--relief-colors", source + ": no elevation/colour entries");
  return ramp;
}

ReliefRamp ReliefRamp::resolved(double min_m, double max_m) const {
  ReliefRamp r = *this;
  for (auto& e : r.entries)
    if (e.percent) {
      e.value = min_m + e.value * (max_m - min_m);
      e.percent = false;
    }
  std::stable_sort(r.entries.begin(), r.entries.end(),
                   [](const ReliefEntry& a, const ReliefEntry& b) { return a.value < b.value; });
  return r;
}

std::array<std::uint8_t, 3> ReliefRamp::color(double h) const {
  const auto& e = entries;
  auto out = [](const std::array<int, 3>& c) {
    return std::array<std::uint8_t, 3>{std::uint8_t(c[0]), std::uint8_t(c[1]), std::uint8_t(c[2])};
  };
  // First entry not below h.
  const auto it = std::lower_bound(e.begin(), e.end(), h, [](const ReliefEntry& a, double v) { return a.value < v; });
  if (it == e.begin()) return out(e.front().rgb);
  if (it == e.end()) return out(e.back().rgb);
  const ReliefEntry& hi = *it;
  const ReliefEntry& lo = *(it - 1);
  if (hi.value == h) return out(hi.rgb);
  const double t = (h - lo.value) / (hi.value - lo.value);
  std::array<std::uint8_t, 3> c{};
  for (int i = 0; i < 3; ++i)
    c[i] = std::uint8_t(std::clamp(int(0.45 + lo.rgb[i] + t * (hi.rgb[i] - lo.rgb[i])), 0, 255));
  return c;
}

std::vector<std::string> named_relief_ramps() { return {"hypsometric", "grey", "bathymetric"}; }

ReliefRamp read_relief_ramp(const std::string& file_or_name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path path = file_or_name;
  if (!fs::is_regular_file(path, ec)) {
    const bool is_name = file_or_name.find('/') == std::string::npos && file_or_name.find('.') == std::string::npos;
    if (!is_name) throw Error("--relief-colors", file_or_name + ": no such colour file");
    std::vector<fs::path> dirs;
    if (const char* env = std::getenv("VOXEL_RELIEF_DIR")) dirs.emplace_back(env);
    char exe[4096];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0)
      dirs.push_back(fs::path(std::string(exe, std::size_t(n))).parent_path() / ".." / "share" / "voxel" / "relief");
    if (*VOXEL_RELIEF_SOURCE_DIR) dirs.emplace_back(VOXEL_RELIEF_SOURCE_DIR);
    path.clear();
    for (const auto& d : dirs)
      if (fs::is_regular_file(d / (file_or_name + ".txt"), ec)) {
        path = d / (file_or_name + ".txt");
        break;
      }
    if (path.empty()) {
      std::string names;
      for (const auto& s : named_relief_ramps()) names += (names.empty() ? "" : ", ") + s;
      throw Error("--relief-colors",
                  "'" + file_or_name + "' is neither a colour file nor a named ramp (" + names + ")");
    }
  }
  std::ifstream in(path);
  if (!in) throw Error("--relief-colors", path.string() + ": cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return parse_relief_ramp(s.str(), path.string());
}

}  // namespace voxel::ingest_detail
