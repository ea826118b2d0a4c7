// Frame ranges ("A-B", inclusive, 0-based) and frame file names.
#include <cstdio>
#include <string>

#include "voxel/core/error.hpp"
#include "voxel/flyover/flyover.hpp"

namespace voxel {

namespace {

// A non-negative whole number made only of digits, or -1 when empty; throws on anything else.
long long parse_index(const std::string& s, const std::string& whole) {
  if (s.empty()) return -1;
  if (s.size() > 9) throw Error("frames", "\"" + whole + "\": frame number " + s + " is too large");
  for (char c : s)
    if (c < '0' || c > '9')
      throw Error("frames", "\"" + whole + "\" is not a frame range A-B (whole numbers, 0-based, inclusive)");
  return std::stoll(s);
}

}  // namespace

FrameRange resolve_frame_range(FrameRange r, int frame_count) {
  if (r.last == -1) r.last = frame_count - 1;
  if (r.first < 0 || r.first > r.last)
    throw Error("frames", std::to_string(r.first) + "-" + std::to_string(r.last) +
                              ": the first frame must be >= 0 and not after the last");
  if (r.last >= frame_count)
    throw Error("frames", std::to_string(r.first) + "-" + std::to_string(r.last) + ": the flyover has " +
                              std::to_string(frame_count) + " frames (0-" + std::to_string(frame_count - 1) + ")");
  return r;
}

FrameRange parse_frame_range(const std::string& text, int frame_count) {
  const auto dash = text.find('-');
  const std::string a = text.substr(0, dash);
  const std::string b = dash == std::string::npos ? a : text.substr(dash + 1);
  const long long first = parse_index(a, text);
  long long last = parse_index(b, text);
  if (first < 0) throw Error("frames", "\"" + text + "\" is not a frame range A-B (whole numbers, 0-based, inclusive)");
  if (last < 0) last = frame_count - 1;  // "A-": to the end
  if (last >= frame_count)
    throw Error("frames", "\"" + text + "\": the flyover has " + std::to_string(frame_count) + " frames (0-" +
                              std::to_string(frame_count - 1) + ")");
  if (first > last) throw Error("frames", "\"" + text + "\": the first frame is after the last");
  return {int(first), int(last)};
}

std::string flyover_frame_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", index);
  return name;
}

}  // namespace voxel
