// The VRT source restriction (see vrt_sources.hpp).
#include "vrt_sources.hpp"

#include <cpl_conv.h>
#include <cpl_minixml.h>

#include <filesystem>
#include <memory>

#include "voxel/core/error.hpp"

namespace fs = std::filesystem;

namespace voxel::ingest_detail {
namespace {

constexpr int kMaxVrtDepth = 8;  // nested VRTs followed at most this deep

bool is_vsi(const std::string& p) { return p.rfind("/vsi", 0) == 0; }

struct XmlDeleter {
  void operator()(CPLXMLNode* n) const { CPLDestroyXMLNode(n); }
};

// Whether `inner` lies inside the folder `root` (both normalised: canonical for local files,
// lexical for /vsi paths).
bool inside(const fs::path& root, const fs::path& inner) {
  auto r = root.begin(), i = inner.begin();
  for (; r != root.end(); ++r, ++i)
    if (i == inner.end() || *r != *i) return false;
  return true;
}

fs::path normalised(const std::string& p) {
  if (is_vsi(p)) return fs::path(p).lexically_normal();
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::path(p).lexically_normal() : c;
}

bool looks_like_vrt(const std::string& p) {
  const std::string ext = fs::path(p).extension().string();
  return ext == ".vrt" || ext == ".VRT";
}

// Every SourceFilename under `node`, resolved against the VRT's folder when relativeToVRT="1";
// `raw` set when a band is a VRTRawRasterBand (GDAL 3.6 has no GDAL_VRT_ENABLE_RAWRASTERBAND).
void collect_sources(const CPLXMLNode* node, const fs::path& vrt_dir, std::vector<std::string>& out, bool& raw) {
  for (; node; node = node->psNext) {
    if (node->eType != CXT_Element) continue;
    if (std::string(node->pszValue) == "VRTRasterBand" &&
        std::string(CPLGetXMLValue(node, "subClass", "")) == "VRTRawRasterBand")
      raw = true;
    if (std::string(node->pszValue) == "SourceFilename") {
      const std::string name = CPLGetXMLValue(node, nullptr, "");
      const bool relative = std::string(CPLGetXMLValue(node, "relativeToVRT", "0")) == "1";
      out.push_back(relative && !is_vsi(name) ? (vrt_dir / name).string() : name);
    }
    collect_sources(node->psChild, vrt_dir, out, raw);
  }
}

void check_file(const std::string& input, const std::string& vrt, const fs::path& root, int depth) {
  std::unique_ptr<CPLXMLNode, XmlDeleter> xml(CPLParseXMLFile(vrt.c_str()));
  if (!xml) throw Error(input, "VRT " + vrt + " cannot be parsed to check its sources");
  std::vector<std::string> sources;
  bool raw = false;
  collect_sources(xml.get(), normalised(vrt).parent_path(), sources, raw);
  if (raw)
    throw Error(input, "VRT " + vrt + " has a VRTRawRasterBand (raw bytes of any file as pixels); refused unless " +
                           "--allow-vrt-sources");
  for (const std::string& s : sources) {
    const fs::path p = normalised(s);
    if (is_vsi(s) != is_vsi(root.string()) || !inside(root, p))
      throw Error(input, "VRT source " + s + " lies outside the input's folder " + root.string() +
                             " (--allow-vrt-sources allows any source)");
    if (looks_like_vrt(s)) {
      if (depth >= kMaxVrtDepth) throw Error(input, "VRTs nested deeper than " + std::to_string(kMaxVrtDepth));
      check_file(input, p.string(), root, depth + 1);
    }
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> vrt_gdal_options(bool allow_vrt_sources) {
  if (allow_vrt_sources) return {{kVrtSourcesOption, "any"}};
  return {{kVrtSourcesOption, "folder"}, {"GDAL_VRT_ENABLE_RAWRASTERBAND", "NO"}, {"GDAL_VRT_ENABLE_PYTHON", "NO"}};
}

void check_vrt_sources(GDALDatasetH ds, const std::string& path) {
  GDALDriverH driver = GDALGetDatasetDriver(ds);
  if (!driver || std::string(GDALGetDriverShortName(driver)) != "VRT") return;
  if (std::string(CPLGetConfigOption(kVrtSourcesOption, "folder")) == "any") return;
  const std::string name = GDALGetDescription(ds);
  if (name.empty() || name.front() == '<')
    throw Error(path, "an inline VRT is refused: its sources have no folder (--allow-vrt-sources allows it)");
  check_file(path, name, normalised(name).parent_path(), 0);
}

}  // namespace voxel::ingest_detail
