#include "error_names.hpp"

#include "voxel/render/params.hpp"

namespace voxel::cli {

std::string error_text(const Error& e) {
  if (auto names = names_of_field(e.subject())) return names->flag + ": " + e.message();
  return e.what();
}

}  // namespace voxel::cli
