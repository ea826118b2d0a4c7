#include "voxel/render/quality_json.hpp"

namespace voxel {

nlohmann::json quality_json(const Quality& q) {
  nlohmann::json j = {{"name", q.name},
                      {"reference", q.reference},
                      {"sampling", q.sampling == Sampling::bilinear ? "bilinear" : "nearest"},
                      {"step_min", q.step_min},
                      {"step_growth", q.step_growth},
                      {"step_increment", q.step_increment},
                      {"span_shift", q.span_shift},
                      {"supersample", q.supersample},
                      {"span_interpolation", q.span_interpolation},
                      {"lod_bias", q.lod_bias}};
  if (q.tolerance) j["tolerance"] = *q.tolerance;  // only when given, so that older plans keep their hashes
  return j;
}

}  // namespace voxel
