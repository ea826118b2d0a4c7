// Strict query parameter parsing (see query.hpp).
#include "query.hpp"

#include <charconv>
#include <cmath>

#include "http_error.hpp"

namespace voxel::server {
namespace {

std::string shown_value(const std::string& s) {
  std::string shown = s.size() > 40 ? s.substr(0, 40) + "..." : s;
  return "\"" + shown + "\"";
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::optional<std::string> QueryReader::text(const std::string& name) {
  asked_.insert(name);
  auto n = params_.count(name);
  if (n == 0) return std::nullopt;
  if (n > 1) throw HttpError(400, name, "given " + std::to_string(n) + " times; give it once");
  return params_.find(name)->second;
}

std::string QueryReader::required_text(const std::string& name) {
  auto v = text(name);
  if (!v) throw HttpError(400, name, "missing required parameter");
  return *v;
}

std::optional<double> QueryReader::number(const std::string& name) {
  auto t = text(name);
  if (!t) return std::nullopt;
  double v = 0;
  const char* begin = t->data();
  const char* end = begin + t->size();
  if (!t->empty() && *begin == '+') ++begin;  // from_chars refuses a leading '+'
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (t->empty() || ec == std::errc::invalid_argument || ptr != end)
    throw HttpError(400, name, shown_value(*t) + " is not a number");
  if (ec == std::errc::result_out_of_range || !std::isfinite(v))
    throw HttpError(400, name, shown_value(*t) + " is not a finite number");
  return v;
}

double QueryReader::required_number(const std::string& name) {
  auto v = number(name);
  if (!v) throw HttpError(400, name, "missing required parameter");
  return *v;
}

std::optional<std::int64_t> QueryReader::integer(const std::string& name) {
  auto t = text(name);
  if (!t) return std::nullopt;
  std::int64_t v = 0;
  const char* begin = t->data();
  const char* end = begin + t->size();
  if (!t->empty() && *begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (t->empty() || ec == std::errc::invalid_argument || ptr != end)
    throw HttpError(400, name, shown_value(*t) + " is not an integer");
  if (ec == std::errc::result_out_of_range) throw HttpError(400, name, shown_value(*t) + " is out of range");
  return v;
}

void QueryReader::refuse_unknown() const {
  for (const auto& [key, value] : params_)
    if (!asked_.count(key)) throw HttpError(400, key, "unknown parameter");
}

void check_open_range(const std::string& name, double v, double lo, double hi, const std::string& unit) {
  if (!(v > lo && v < hi))
    throw HttpError(400, name, format_number(v) + " is outside (" + format_number(lo) + ", " +
                                   format_number(hi) + ")" + (unit.empty() ? "" : " " + unit));
}

void check_closed_range(const std::string& name, double v, double lo, double hi, const std::string& unit) {
  if (!(v >= lo && v <= hi))
    throw HttpError(400, name, format_number(v) + " is outside [" + format_number(lo) + ", " +
                                   format_number(hi) + "]" + (unit.empty() ? "" : " " + unit));
}

}  // namespace voxel::server
