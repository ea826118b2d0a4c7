#pragma once
// A double as the shortest decimal that reads back as the same double ("0.1", not
// "0.10000000000000001"), locale-free: for error messages that quote a value.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace voxel {

inline std::string number_text(double v) {
  char text[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;  // NaN and infinities print as "nan", "inf"
}

}  // namespace voxel
