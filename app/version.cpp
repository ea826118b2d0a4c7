// `voxel --version`: the program's version, the git revision it was built from, and the versions
// of the libraries that decide its output (raster reading, geodesy, PNG, HTTP).
#include "version.hpp"

#include <gdal.h>
#include <png.h>

#include <GeographicLib/Config.h>

const char* voxel_git_revision();  // generated at build time (app/cmake/git_revision.cmake)

namespace voxel {

std::string version_text() {
  std::string text = std::string("voxel ") + VOXEL_VERSION + " (git " + voxel_git_revision() + ")\n";
  text += std::string("GDAL ") + GDALVersionInfo("RELEASE_NAME") + "\n";
  text += std::string("GeographicLib ") + GEOGRAPHICLIB_VERSION_STRING + "\n";
  text += std::string("libpng ") + png_get_libpng_ver(nullptr) + "\n";
  text += std::string("cpp-httplib ") + VOXEL_HTTPLIB_VERSION;
  return text;
}

}  // namespace voxel
