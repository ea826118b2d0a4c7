// Nearest subcommand or flag (see suggest.hpp): Levenshtein distance over the names CLI11 knows.
#include "suggest.hpp"

#include <algorithm>
#include <string_view>

namespace voxel::cli {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::vector<std::string> long_flags(const CLI::App& cmd) {
  std::vector<std::string> out;
  for (const CLI::Option* o : cmd.get_options())
    for (const std::string& n : o->get_lnames()) out.push_back("--" + n);
  return out;
}

}  // namespace

std::optional<std::string> nearest_word(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d == 0) return std::nullopt;  // a known word: nothing to suggest
    if (!best || d < best_distance) best = c, best_distance = d;
  }
  // "--" and the like count as letters of the word: compare the name part only.
  const std::size_t letters = std::string_view(word).find_first_not_of('-') == std::string_view::npos
                                  ? 0
                                  : word.size() - std::string_view(word).find_first_not_of('-');
  if (!best || best_distance > 2 || 2 * best_distance >= letters) return std::nullopt;
  return best;
}

std::optional<std::string> usage_suggestion(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  const std::string first = argv[1];
  std::vector<std::string> names;
  CLI::App* cmd = nullptr;
  for (CLI::App* c : app.get_subcommands([](CLI::App*) { return true; })) {
    names.push_back(c->get_name());
    if (c->get_name() == first) cmd = c;
  }
  if (!cmd) {
    if (first.rfind("-", 0) == 0) return std::nullopt;
    if (auto n = nearest_word(first, names)) return "did you mean " + *n + "?";
    return std::nullopt;
  }
  const std::vector<std::string> flags = long_flags(*cmd);
  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg.size() < 3) continue;
    arg = arg.substr(0, arg.find('='));
    if (std::find(flags.begin(), flags.end(), arg) != flags.end()) continue;
    if (auto n = nearest_word(arg, flags)) return "did you mean " + *n + "?";
  }
  return std::nullopt;
}

}  // namespace voxel::cli
