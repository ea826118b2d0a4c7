// Strict query parameter parsing (see query.hpp).
#include "query.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "http_error.hpp"
#include "voxel/core/number_text.hpp"
#include "voxel/render/params.hpp"

namespace voxel::server {
namespace {

std::string shown_value(const std::string& s) {
  std::string shown = s.size() > 40 ? s.substr(0, 40) + "..." : s;
  return "\"" + shown + "\"";
}

// Percent-decoding of a query key ('+' is a space in form encoding).
std::string decode_key(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
               std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

}  // namespace

QueryReader::QueryReader(const std::multimap<std::string, std::string>& params, const std::string& raw_target)
    : params_(params) {
  auto q = raw_target.find('?');
  if (q == std::string::npos) return;
  std::string query = raw_target.substr(q + 1);
  std::size_t start = 0;
  while (start <= query.size()) {
    auto amp = query.find('&', start);
    std::string pair = query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
    if (!pair.empty()) ++raw_counts_[decode_key(pair.substr(0, pair.find('=')))];
    if (amp == std::string::npos) break;
    start = amp + 1;
  }
}

std::optional<std::string> QueryReader::text(const std::string& name) {
  asked_.insert(name);
  std::size_t n = params_.count(name);
  if (auto it = raw_counts_.find(name); it != raw_counts_.end()) n = std::max(n, std::size_t(it->second));
  if (n == 0) return std::nullopt;
  if (n > 1) throw HttpError(400, name, "given " + std::to_string(n) + " times; give it once");
  return params_.find(name)->second;
}

std::vector<std::string> QueryReader::texts(const std::string& name, std::size_t max_count) {
  asked_.insert(name);
  std::size_t n = params_.count(name);
  if (auto it = raw_counts_.find(name); it != raw_counts_.end()) n = std::max(n, std::size_t(it->second));
  if (n > max_count)
    throw HttpError(400, name, "given " + std::to_string(n) + " times; give it at most " + std::to_string(max_count));
  std::vector<std::string> out;
  for (auto [it, end] = params_.equal_range(name); it != end; ++it) out.push_back(it->second);
  return out;
}

std::string QueryReader::required_text(const std::string& name) {
  auto v = text(name);
  if (!v) throw HttpError(400, name, "missing required parameter");
  return *v;
}

std::optional<double> QueryReader::number(const std::string& name) {
  auto t = text(name);
  if (!t) return std::nullopt;
  std::string error;
  auto v = number_from_text(*t, error);
  if (!v) throw HttpError(400, name, shown_value(*t) + " " + error);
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
  if (!t->empty() && *begin == '+' && t->size() > 1 && begin[1] != '-' && begin[1] != '+') ++begin;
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

std::optional<double> table_number(QueryReader& q, const std::string& name) {
  auto v = q.number(name);
  if (v)
    if (auto e = domain_error(render_param(name), *v)) throw HttpError(400, name, *e);
  return v;
}

double required_table_number(QueryReader& q, const std::string& name) {
  if (!q.has(name)) (void)q.required_number(name);  // throws "missing required parameter"
  return *table_number(q, name);
}

std::string table_choice(QueryReader& q, const std::string& name, const std::string& fallback) {
  auto v = q.text(name);
  if (!v) return fallback;
  if (auto e = choice_error(render_param(name), *v)) throw HttpError(400, name, *e);
  return *v;
}

}  // namespace voxel::server
