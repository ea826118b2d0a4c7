#pragma once
// Doubles as text, locale-free. number_text: the shortest decimal that reads back as the same
// double ("0.1", not "0.10000000000000001"), for messages, labels and files that quote a value.
// fixed_text: a set number of decimals ("2.50"), for tables and headers of measured figures.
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

inline std::string fixed_text(double v, int decimals) {
  char text[352];  // DBL_MAX with %.17f needs 309 + 1 + 17 characters and the sign
  std::snprintf(text, sizeof text, "%.*f", decimals < 0 ? 0 : decimals > 17 ? 17 : decimals, v);
  return text;
}

}  // namespace voxel
