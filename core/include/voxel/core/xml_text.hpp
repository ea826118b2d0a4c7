#pragma once
// Text inside XML: the XMP packet of a still (codec) and a dataset's VRT files (ingest).
#include <string>
#include <string_view>

namespace voxel {

// `text` with &, <, >, " and newline as entities: safe in element content and in a "-quoted
// attribute (where a raw newline would read back as a space).
inline std::string xml_escaped(std::string_view text) {
  std::string out;
  for (char c : text) switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\n':
        out += "&#10;";
        break;
      default:
        out += c;
    }
  return out;
}

}  // namespace voxel
