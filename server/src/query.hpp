#pragma once
// Strict reading of query parameters: each at most once, numbers finite and whole, domains checked
// through the parameter table, unknown parameters refused. Every failure is an HttpError(400) naming the parameter.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace voxel::server {

class QueryReader {
 public:
  // `raw_target` is the request target as sent ("/path?a=1&a=1"): httplib drops a repeated
  // identical key=value pair from `params`, so repetitions are counted from the raw text.
  QueryReader(const std::multimap<std::string, std::string>& params, const std::string& raw_target);

  bool has(const std::string& name) const { return params_.count(name) > 0; }
  // The value, or nullopt when absent; repeated parameters are refused.
  std::optional<std::string> text(const std::string& name);
  std::string required_text(const std::string& name);
  // Every value of a parameter that may be given up to `max_count` times (more is refused).
  std::vector<std::string> texts(const std::string& name, std::size_t max_count);
  // A finite decimal number (no NaN, no infinity, no trailing text).
  std::optional<double> number(const std::string& name);
  double required_number(const std::string& name);
  // An integer in [lo, hi]; the limit error says which bound.
  std::optional<std::int64_t> integer(const std::string& name);
  // Call last: any parameter not asked for is unknown.
  void refuse_unknown() const;

 private:
  const std::multimap<std::string, std::string>& params_;
  std::map<std::string, int> raw_counts_;
  std::set<std::string> asked_;
};

// Parameters checked against their row of the parameter table (voxel/render/params.hpp); errors
// name the parameter. A number, or nullopt when absent:
std::optional<double> table_number(QueryReader& q, const std::string& name);
double required_table_number(QueryReader& q, const std::string& name);
// The choice given for `name` (its row's values), or `fallback` when absent.
std::string table_choice(QueryReader& q, const std::string& name, const std::string& fallback);

}  // namespace voxel::server
